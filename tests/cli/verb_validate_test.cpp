// `vantage validate SCENE`.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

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

// Each room mesh with its triangles (before and after decimation) and its
// bounds in metres, after the stated up axis and unit.
TEST(Validate, ReportsEachMeshTrianglesAndBounds) {
  const TempDir dir("vantage_cli_validate_mesh");
  // One triangle, y-up millimetres: world (0,0,0), (1,0,0), (0,0.5,2) m.
  WriteFile(dir / "tri.obj", "v 0 0 0\nv 1000 0 0\nv 0 2000 -500\nf 1 2 3\n");
  // A 20 x 20 bumpy patch (800 triangles) over [0, 2] x [0, 2] m, budget 100.
  std::string grid;
  for (int j = 0; j <= 20; ++j)
    for (int i = 0; i <= 20; ++i)
      grid += "v " + std::to_string(0.1 * i) + " " + std::to_string(0.1 * j) + " " +
              std::to_string(1.0 + 0.05 * ((i * i * 31 + j * j * 17 + i * j * 7) % 5)) +
              "\n";
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const int a = 1 + j * 21 + i;
      grid += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " +
              std::to_string(a + 22) + " " + std::to_string(a + 21) + "\n";
    }
  WriteFile(dir / "grid.obj", grid);
  WriteFile(
      dir / "scene.yaml",
      Replace(PillarSceneText(), "room:\n",
              "room:\n  meshes:\n    - {name: tri, file: tri.obj, up: y, unit: mm}\n"
              "    - {name: grid, file: grid.obj, max_triangles: 100}\n"));
  const CliResult r = RunVantage({"validate", dir / "scene.yaml"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("  mesh tri: 1 triangle, bounds [0.000, 0.000, 0.000] - "
                               "[1.000, 0.500, 2.000] m\n"));
  EXPECT_THAT(r.out, HasSubstr("  mesh grid: 800 triangles decimated to "));
  const size_t at = r.out.find("  mesh grid: 800 triangles decimated to ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const int kept = std::stoi(r.out.substr(at + 40));
  EXPECT_LE(kept, 100);
  EXPECT_GT(kept, 10);
  EXPECT_THAT(r.out.substr(at), HasSubstr(" mm), bounds ["));
}

}  // namespace
}  // namespace vantage::cli::testing
