#pragma once
// A fresh directory for one test's files: under the system's temporary
// folder, named after the test and the process, so that two builds' suites
// (or two ctest runs) on one machine never share or delete each other's files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace wolf::test {

inline std::filesystem::path scratch_directory() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("wolf_") + info->test_suite_name() + "_" + info->name() + "_" +
                     std::to_string(::getpid());
  for (char& c : name)
    if (c == '/') c = '_';  // parameterised names
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace wolf::test
