find_package(GTest REQUIRED)
include(GoogleTest)

# Test labels (`ctest -L <label>`): `unit` and `integration` are the fast tests
# of tests/unit and tests/integration; `slow` holds every test of over ~2 s,
# whichever folder it lives in. `ctest` without -L runs all of them.
#
# wolf_discover_tests(<executable> <label> [SLOW <gtest-name> ...]) registers
# the executable's GoogleTest cases under <label>, the ones named after SLOW
# (Suite.Name) under `slow`.
function(wolf_discover_tests executable label)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "SLOW;PROPERTIES")
  if(arg_SLOW)
    list(JOIN arg_SLOW ":" slow_filter)
    gtest_discover_tests(${executable} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${slow_filter}"
                         TEST_LIST ${executable}_fast PROPERTIES LABELS ${label} ${arg_PROPERTIES})
    gtest_discover_tests(${executable} DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow_filter}"
                         TEST_LIST ${executable}_slow PROPERTIES LABELS slow ${arg_PROPERTIES})
  else()
    gtest_discover_tests(${executable} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label}
                         ${arg_PROPERTIES})
  endif()
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
if(WOLF_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
