// Acceptance (issue 12): examples/l-office (room shell + roi.from_room) plans to
// the same camera count as the same room written by hand
// (tests/data/l-office-by-hand.yaml: wall boxes, ROI polygon, exclusion boxes).
// Both plans use the same seed and a coarse candidate grid (1 m, 20 deg, 35 deg)
// on which the selection is proven optimal, so the test is short and the counts
// do not depend on time limits; the default-grid figures are in
// docs/performance.md.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace vantage::cli::testing {
namespace {

int PlannedCameras(const std::string& scene, const TempDir& dir, const std::string& out) {
  const CliResult r =
      RunVantage({"plan", scene, "-o", dir / out, "--json", "--no-progress", "--seed",
                  "3", "--s-step", "1", "--pitch-step", "20", "--yaw-step", "35",
                  "--no-refine", "--no-bound"},
                 dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  if (r.exit_code != 0) return -1;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["uncovered"], 0) << r.out;
  // Proven optimal on this grid: the count does not depend on timing.
  EXPECT_EQ(summary["optimal_for_grid"], true) << r.out;
  return static_cast<int>(nlohmann::json::parse(ReadFile(dir / out))["cameras"].size());
}

TEST(LOffice, ShellSceneAndHandWrittenScenePlanTheSameCount) {
  const TempDir dir("vantage_cli_l_office");
  const std::string src = VANTAGE_SOURCE_DIR;
  const int shell = PlannedCameras(src + "/examples/l-office/scene.yaml", dir, "a.json");
  const int hand =
      PlannedCameras(src + "/tests/data/l-office-by-hand.yaml", dir, "b.json");
  EXPECT_GT(shell, 0);
  EXPECT_EQ(shell, hand);
  // The same problem: either layout covers the same points as often in both
  // scenes (walls as the shell or as boxes occlude alike).
  for (const char* layout : {"a.json", "b.json"}) {
    long long sum_n[2] = {-1, -2};
    int i = 0;
    for (const std::string& scene : {src + "/examples/l-office/scene.yaml",
                                     src + "/tests/data/l-office-by-hand.yaml"}) {
      const CliResult c = RunVantage({"check", scene, dir / layout, "--json"}, dir);
      EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
      if (c.exit_code == 0)
        sum_n[i] = nlohmann::json::parse(c.out)["sum_n"].get<long long>();
      ++i;
    }
    EXPECT_EQ(sum_n[0], sum_n[1]) << layout;
  }
  // The shell scene validates and names its shell.
  const CliResult v =
      RunVantage({"validate", src + "/examples/l-office/scene.yaml"}, dir);
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("shell       1 floor polygon, 0 holes, ceiling 2.800 m"),
            std::string::npos)
      << v.out;
}

}  // namespace
}  // namespace vantage::cli::testing
