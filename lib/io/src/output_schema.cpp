#include "wolf/io/output_schema.hpp"

#include <sstream>

namespace wolf {
namespace {

std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> out;
  std::stringstream ss(path);
  for (std::string s; std::getline(ss, s, '/');)
    if (!s.empty()) out.push_back(s);
  return out;
}

}  // namespace

bool output_path_matches(const std::string& pattern, const std::string& path) {
  const std::vector<std::string> p = segments(pattern), q = segments(path);
  if (p.size() != q.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool wildcard = p[i].size() > 2 && p[i].front() == '<' && p[i].back() == '>';
    if (!wildcard && p[i] != q[i]) return false;
  }
  return true;
}

std::vector<std::string> undeclared_datasets(const std::vector<OutputSection>& sections,
                                             const std::vector<std::string>& written) {
  std::vector<std::string> undeclared;
  for (const std::string& path : written) {
    bool declared = false;
    for (const OutputSection& s : sections)
      for (const OutputDataset& d : s.datasets)
        declared = declared || output_path_matches(d.path, path);
    if (!declared) undeclared.push_back(path);
  }
  return undeclared;
}

std::string output_sections_markdown(const std::vector<OutputSection>& sections) {
  std::string md;
  for (const OutputSection& s : sections) {
    md += s.title + ":\n\n| path | shape | unit | content |\n|---|---|---|---|\n";
    for (const OutputDataset& d : s.datasets)
      md += "| `" + d.path + "` | " + d.shape + " | " + (d.unit.empty() ? "-" : d.unit) + " | " +
            d.content + " |\n";
    md += "\n";
  }
  return md;
}

}  // namespace wolf
