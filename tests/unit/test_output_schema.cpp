// The result file's schema table: path patterns, the writer's check, the
// games' sections, and the document generated from it.
#include <gtest/gtest.h>

#include "wolf/games/registry.hpp"
#include "wolf/runner/output_schema.hpp"

namespace wolf {
namespace {

TEST(OutputSchema, PatternsMatchOneSegmentPerPlaceholder) {
  EXPECT_TRUE(output_path_matches("/agents/<name>/truth/x", "/agents/jammer/truth/x"));
  EXPECT_FALSE(output_path_matches("/agents/<name>/truth/x", "/agents/a/b/truth/x"));
  EXPECT_FALSE(output_path_matches("/agents/<name>/truth/x", "/agents/a/truth/u"));
  EXPECT_FALSE(output_path_matches("/solver/steps", "/solver/steps/extra"));
  EXPECT_TRUE(output_path_matches("/solver/steps", "/solver/steps"));
}

TEST(OutputSchema, TheWriterCheckFindsUndeclaredDatasets) {
  const std::vector<std::string> written = {"/agents/a/truth/x", "/metrics/constraints",
                                            "/metrics/undocumented", "/solver/steps"};
  EXPECT_EQ(undeclared_datasets(output_schema(), written),
            std::vector<std::string>{"/metrics/undocumented"});
}

TEST(OutputSchema, EveryGameDeclaresItsMetricsUnderItsKeyAndTheDocumentListsThem) {
  const std::vector<OutputSection> schema = output_schema();
  const std::string document = output_format_document();
  for (const auto& game : game_plugins()) {
    const std::vector<OutputDataset> outputs = game->outputs();
    ASSERT_FALSE(outputs.empty()) << game->key();
    for (const OutputDataset& d : outputs) {
      EXPECT_EQ(d.path.rfind("/metrics/" + game->key() + "/", 0), 0u) << d.path;
      EXPECT_NE(document.find("`" + d.path + "`"), std::string::npos) << d.path;
    }
  }
  for (const OutputSection& s : schema)
    for (const OutputDataset& d : s.datasets)
      EXPECT_NE(document.find("`" + d.path + "`"), std::string::npos) << d.path;
}

// The paths the runner writes and `wolf summarize` reads are the table's.
TEST(OutputSchema, TheNamedPathsAreDeclared) {
  using namespace output_path;
  const std::vector<std::string> named = {kConstraints, kSteps,           kStepIterations,
                                          kIterations,  kUtilisation,     kWorstUtilisation,
                                          kBoundRatios, kWorstBoundRatios};
  EXPECT_TRUE(undeclared_datasets(output_schema(), named).empty());
}

}  // namespace
}  // namespace wolf
