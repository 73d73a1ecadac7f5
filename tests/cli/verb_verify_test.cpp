// `vantage verify`: exit codes 0 / 1 / 2, the text and JSON reports, tolerance
// overrides and malformed as-built files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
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

// The acceptance scene of the ceiling example (a ceiling surface and a wall rail
// with its own tighter bounds): plan, every export, and verify of an as-built
// generated from the plan, end to end through the binary.
TEST(CeilingExample, PlansExportsAndVerifies) {
  const TempDir dir("vantage_cli_ceiling");
  const std::string scene_path =
      std::string(VANTAGE_SOURCE_DIR) + "/examples/ceiling/scene.yaml";
  const geometry::Scene scene = geometry::LoadScene(scene_path);
  const std::string plan = dir / "plan.json";
  CliResult r = RunVantage({"plan", scene_path, "-o", plan, "--no-progress"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("uncovered     0"));
  const layout::Layout layout = layout::LoadLayout(plan, &scene);
  int on_ceiling = 0;
  for (const layout::PlacedCamera& c : layout.cameras) {
    if (c.surface) {
      ++on_ceiling;
      EXPECT_EQ(c.surface->surface_id, "ceiling");
    }
  }
  EXPECT_GT(on_ceiling, 0);
  // Every camera inside its own mount's bounds (the rail's are tighter than the
  // global ones).
  EXPECT_TRUE(layout::OutOfBounds(layout, scene).empty());
  for (const layout::PlacedCamera& c : layout.cameras) {
    if (c.rail) {
      EXPECT_LE(c.rail->state.pitch, DegToRad(35.0) + 1e-9) << c.id;
    }
  }

  // Exports: the CSV states the surface and the camera's surface coordinates.
  r = RunVantage({"export", scene_path, plan, "--format", "csv"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("surface_id,surface_u_m,surface_v_m\n"));
  for (const layout::PlacedCamera& c : layout.cameras)
    if (c.surface) {
      char cells[64];
      std::snprintf(cells, sizeof cells, ",ceiling,%.4f,%.4f\n", c.surface->state.u,
                    c.surface->state.v);
      EXPECT_THAT(r.out, HasSubstr(cells));
    }
  for (const char* format : {"svg", "pdf", "json"}) {
    const std::string out = dir / (std::string("plan.") + format);
    r = RunVantage({"export", scene_path, plan, "-o", out}, dir);
    ASSERT_EQ(r.exit_code, 0) << format << ": " << r.err;
    const std::string bytes = ReadFile(out);
    EXPECT_GT(bytes.size(), 1000u) << format;
    if (std::string(format) == "pdf") {
      EXPECT_THAT(bytes, StartsWith("%PDF"));
    } else if (std::string(format) == "svg") {
      EXPECT_THAT(bytes, HasSubstr("<svg"));
    }
  }
  EXPECT_EQ(layout::LoadLayout(dir / "plan.json", &scene).cameras.size(),
            layout.cameras.size());

  // check, and verify against an as-built that measured the plan exactly.
  r = RunVantage({"check", scene_path, plan}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ceiling"));
  layout::AsBuilt as_built;
  for (const layout::PlacedCamera& c : layout.cameras) {
    layout::AsBuiltCamera b;
    b.id = c.id;
    b.position = c.position;
    b.world_R_camera = geometry::RotationFromYpr(c.orientation);
    as_built.cameras.push_back(b);
  }
  const std::string built = dir / "asbuilt.yaml";
  WriteFile(built, layout::AsBuiltToYaml(as_built));
  r = RunVantage({"verify", scene_path, plan, built, "--json"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  ASSERT_TRUE(nlohmann::json::accept(r.out)) << r.out;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["all_pass"]);
  EXPECT_TRUE(doc["out_of_bounds"].empty());
  int surface_ids = 0;
  for (const auto& c : doc["cameras"]) surface_ids += c.contains("surface_id");
  EXPECT_EQ(surface_ids, on_ceiling);

  // --method paper refuses surfaces, saying what to use.
  r = RunVantage({"plan", scene_path, "-o", dir / "paper.json", "--method", "paper"},
                 dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err,
              HasSubstr("surfaces: not supported by --method paper, use setcover"));
}

// A planned camera outside its rail's bounds is reported by check and verify
// (as a warning: the exit code follows coverage and tolerances).
TEST_F(Verify, OutOfBoundsCamerasAreReported) {
  const std::string tight = dir_ / "tight.yaml";
  WriteFile(tight, Replace(InstallerSceneText(), "    inward: left\n",
                           "    inward: left\n    bounds: {pitch_deg: [10, 30]}\n"));
  CliResult r = RunVantage({"check", tight, layout_path_}, dir_);
  EXPECT_THAT(r.out, HasSubstr("warning: out of bounds: cam1: pitch 38.5 deg outside "
                               "rail \"wall\"'s [10, 30] deg"));
  r = RunVantage({"verify", tight, layout_path_, AsBuiltFile(0.0, 0.0)}, dir_);
  EXPECT_THAT(r.out,
              HasSubstr("warning: planned camera out of bounds: cam1: pitch 38.5"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
}

}  // namespace
}  // namespace vantage::cli::testing
