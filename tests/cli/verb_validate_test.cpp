// `vantage validate SCENE`.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "cli_runner.hpp"

namespace vantage::cli::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(Validate, SeedLabSummary) {
  const TempDir dir("vantage_cli_validate");
  const std::string scene =
      std::string(VANTAGE_SOURCE_DIR) + "/examples/seed-lab/scene.yaml";
  const CliResult r = RunVantage({"validate", scene}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // Paper 001: 21 204 points, a 12.73 m rail, 57 x 43 deg reduced to 50 x 36 deg.
  EXPECT_THAT(r.out, HasSubstr("21204 points, grid step 0.100 m"));
  EXPECT_THAT(r.out, HasSubstr("lab: length 12.730 m"));
  EXPECT_THAT(r.out, HasSubstr("full FOV    57.00 x 43.00 deg"));
  EXPECT_THAT(r.out, HasSubstr("reduced FOV 50.00 x 36.00 deg"));
  EXPECT_THAT(r.out, HasSubstr("depth 0.490 - 4.370 m"));
  EXPECT_THAT(r.out, HasSubstr("k = 1"));
  EXPECT_THAT(r.out, HasSubstr("\nOK\n"));
}

TEST(Validate, TestSceneCountsItsPoints) {
  const TempDir dir("vantage_cli_validate_pillar");
  WriteFile(dir / "pillar.yaml", PillarSceneText());
  const CliResult r = RunVantage({"validate", dir / "pillar.yaml"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // 11 x 11 x 7 grid minus the pillar's 2 x 2 columns.
  EXPECT_THAT(r.out, HasSubstr("819 points"));
  EXPECT_THAT(r.out, HasSubstr("1 box, 0 prisms, 0 meshes (12 triangles)"));
  EXPECT_THAT(r.out, HasSubstr("occlusion on"));
}

TEST(Validate, BadSceneExitsTwoWithFileAndLine) {
  const TempDir dir("vantage_cli_validate_bad");
  // A misspelt key ("closed" -> "closd").
  const std::string text =
      Replace(PillarSceneText(), "    closed: false", "    closd: false");
  const int line = 1 + static_cast<int>(std::count(
                           text.begin(), text.begin() + text.find("closd"), '\n'));
  WriteFile(dir / "bad.yaml", text);
  const CliResult r = RunVantage({"validate", dir / "bad.yaml"}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, StartsWith(dir / "bad.yaml" + ":" + std::to_string(line) + ": "));
  EXPECT_THAT(r.err, HasSubstr("closd"));

  const CliResult missing = RunVantage({"validate", dir / "none.yaml"}, dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, StartsWith(dir / "none.yaml"));
}

}  // namespace
}  // namespace vantage::cli::testing
