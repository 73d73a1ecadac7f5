// `vantage verify`: exit codes 0 / 1 / 2, the text and JSON reports, tolerance
// overrides and malformed as-built files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "installer_scene.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/asbuilt.hpp"
#include "vantage/layout/layout_io.hpp"

namespace vantage::cli::testing {
namespace {

using geometry::DegToRad;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class Verify : public ::testing::Test {
 protected:
  Verify() : dir_("vantage_cli_verify") {
    scene_path_ = dir_ / "scene.yaml";
    WriteFile(scene_path_, InstallerSceneText());
    scene_ = geometry::LoadScene(scene_path_);
    layout_ = layout::LayoutFromRailStates(
        scene_, {{"wall", {3.0, DegToRad(38.5), DegToRad(-11.0)}}});
    layout_path_ = dir_ / "layout.json";
    layout::SaveLayout(layout_, layout_path_);
  }

  // The plan as measured, camera 0 turned by `dyaw_deg` and moved by `dx`.
  std::string AsBuiltFile(double dyaw_deg, double dx) {
    layout::AsBuilt a;
    layout::AsBuiltCamera c;
    c.id = layout_.cameras[0].id;
    geometry::YawPitchRoll o = layout_.cameras[0].orientation;
    o.yaw += DegToRad(dyaw_deg);
    c.world_R_camera = geometry::RotationFromYpr(o);
    c.position = layout_.cameras[0].position + Eigen::Vector3d(dx, 0, 0);
    a.cameras.push_back(c);
    const std::string path = dir_ / ("asbuilt_" + std::to_string(files_++) + ".yaml");
    WriteFile(path, layout::AsBuiltToYaml(a));
    return path;
  }

  TempDir dir_;
  std::string scene_path_, layout_path_;
  geometry::Scene scene_;
  layout::Layout layout_;
  int files_ = 0;
};

TEST_F(Verify, WithinToleranceExitsZero) {
  const CliResult r =
      RunVantage({"verify", scene_path_, layout_path_, AsBuiltFile(1.0, -0.01)}, dir_);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("PASS"));
  EXPECT_THAT(r.out, HasSubstr("all cameras PASS; coverage complete"));
}

TEST_F(Verify, BeyondToleranceExitsOneWithCorrections) {
  const std::string built = AsBuiltFile(3.0, 0.0);
  CliResult r = RunVantage({"verify", scene_path_, layout_path_, built}, dir_);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ADJUST"));
  EXPECT_THAT(r.out, HasSubstr("cam1: turn 3.0 deg right (clockwise seen from above)"));
  r = RunVantage({"verify", scene_path_, layout_path_, built, "--json"}, dir_);
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_TRUE(nlohmann::json::accept(r.out)) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["cameras"][0]["verdict"], "ADJUST");
  EXPECT_NEAR(j["cameras"][0]["error"]["yaw_deg"].get<double>(), 3.0, 1e-6);
  // A wider tolerance on the command line accepts it.
  r = RunVantage({"verify", scene_path_, layout_path_, built, "--angle-tol-deg", "4"},
                 dir_);
  EXPECT_EQ(r.exit_code, 0) << r.out;
}

// --volume: the cell figures of the as-built poses, full and reduced FOV, in
// the text and JSON; they partition the cells and never certify more cells than
// the samples cover; without the flag there is no volume section.
TEST_F(Verify, VolumeReportsCellsForBothFovs) {
  const std::string asbuilt = AsBuiltFile(1.0, -0.01);
  const CliResult r = RunVantage(
      {"verify", scene_path_, layout_path_, asbuilt, "--json", "--volume"}, dir_);
  ASSERT_TRUE(nlohmann::json::accept(r.out)) << r.out << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  for (const char* fov : {"full_fov", "reduced_fov"}) {
    SCOPED_TRACE(fov);
    const nlohmann::json& v = doc["volume"][fov];
    const size_t points = doc["coverage"][fov]["points"];
    const size_t covered = points - doc["coverage"][fov]["uncovered"].get<size_t>();
    EXPECT_EQ(v["cells"], points);
    EXPECT_EQ(v["certified"].get<size_t>() + v["uncertain"].get<size_t>() +
                  v["uncovered"].get<size_t>(),
              points);
    EXPECT_LE(v["certified"].get<size_t>(), covered);
    EXPECT_EQ(v["uncovered"], doc["coverage"][fov]["uncovered"]);
  }
  // The reduced FOV is inside the full one: it certifies no more cells.
  EXPECT_LE(doc["volume"]["reduced_fov"]["certified"],
            doc["volume"]["full_fov"]["certified"]);
  const bool certified =
      doc["volume"]["full_fov"]["certified"] == doc["volume"]["full_fov"]["cells"];
  EXPECT_EQ(doc["coverage_complete"], certified);
  const CliResult text =
      RunVantage({"verify", scene_path_, layout_path_, asbuilt, "--volume"}, dir_);
  EXPECT_THAT(text.out, HasSubstr("Volume (each point's cell covered in full"));
  const CliResult plain =
      RunVantage({"verify", scene_path_, layout_path_, asbuilt}, dir_);
  EXPECT_EQ(plain.out.find("Volume"), std::string::npos);
}

TEST_F(Verify, VolumeRefusesCellsLargerThanTheFov) {
  const std::string big = dir_ / "big.yaml";
  WriteFile(big, Replace(InstallerSceneText(), "step: 0.1", "step: 4"));
  const CliResult r =
      RunVantage({"verify", big, layout_path_, AsBuiltFile(0.0, 0.0), "--volume"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("roi.step: cells of 4"));
  EXPECT_EQ(r.out, "");
}

TEST_F(Verify, MalformedAsBuiltExitsTwoWithFileAndLine) {
  const std::string bad = dir_ / "bad.yaml";
  WriteFile(bad,
            "cameras:\n  - id: cam1\n    position: [3, 0, 2.5]\n"
            "    quaternion_wxyz: [1, 0, 0, 1]\n");
  CliResult r = RunVantage({"verify", scene_path_, layout_path_, bad}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err,
              StartsWith(bad + ":4: cameras[0].quaternion_wxyz: a rotation quaternion "
                               "must have norm 1"));
  EXPECT_TRUE(r.out.empty());
  r = RunVantage({"verify", scene_path_, layout_path_, dir_ / "missing.yaml"}, dir_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("cannot open the as-built file"));
}

}  // namespace
}  // namespace vantage::cli::testing
