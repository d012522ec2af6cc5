#pragma once
// A described table of the datasets of a result file: what the writer may
// write (it refuses a dataset the table does not declare), what readers read,
// and what docs/output-format.md lists (generated from it).
#include <string>
#include <vector>

namespace wolf {

struct OutputDataset {
  // The dataset's path; a segment in angle brackets ("<name>") stands for
  // any one segment (an agent's name).
  std::string path;
  std::string shape;  // in the symbols of its section, e.g. "K x n"
  std::string unit;   // "" when the content gives the units
  std::string content;
};

// A section of the table: the datasets written in some modes.
struct OutputSection {
  std::string title;  // e.g. "In `--mode falcon` (N = number of knot intervals)"
  std::vector<OutputDataset> datasets;
};

// Whether `path` matches the pattern `pattern` (segments in angle brackets
// match any one segment).
bool output_path_matches(const std::string& pattern, const std::string& path);

// The paths among `written` that no dataset of `sections` declares.
std::vector<std::string> undeclared_datasets(const std::vector<OutputSection>& sections,
                                             const std::vector<std::string>& written);

// The sections as Markdown tables (path, shape, unit, content).
std::string output_sections_markdown(const std::vector<OutputSection>& sections);

}  // namespace wolf
