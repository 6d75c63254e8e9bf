// The quality report shipped beside the default metric (shown by the Studio's metric
// panel) is what `aggregate` reports on the panel's judgments today.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "blendmetric/io/embedded_assets.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

TEST(ShippedQualityReport, MatchesAggregateOnThePanel) {
  const auto panel =
      std::filesystem::path(BLENDMETRIC_SOURCE_DIR) / ".." / "shared" / "panels" / "ict-train-v1";
  if (!std::filesystem::exists(panel / "responses.csv"))
    GTEST_SKIP() << "the ict-train-v1 panel is not in ../shared";
  const std::string* shipped = find_embedded_asset("metrics/ict-panels-v4.quality.txt");
  ASSERT_NE(shipped, nullptr);
  testing::TempDir dir;
  const auto r =
      testing::run_cli("aggregate " + (panel / "responses.csv").string() + " --triplets " +
                       (panel / "triplets.csv").string() + " -o " + (dir / "labels.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out + r.err);
  std::string line;
  int compared = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line.find("written to") != std::string::npos) continue;
    EXPECT_NE(shipped->find(line), std::string::npos) << "not in the shipped report: " << line;
    ++compared;
  }
  EXPECT_GE(compared, 5);
}

}  // namespace
}  // namespace blendmetric
