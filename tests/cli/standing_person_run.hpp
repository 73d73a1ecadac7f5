#pragma once
// The inputs of the simulate and track CLI tests: the seed lab, four cameras
// mid-edge looking inwards 25 deg down, and a person standing 3 s at (1.0,
// 1.75) facing +x.

#include <string>

#include "cli_runner.hpp"
#include "vantage/geometry/scene_io.hpp"
#include "vantage/geometry/units.hpp"
#include "vantage/layout/layout_io.hpp"

namespace vantage::cli::testing {

struct StandingPersonRun {
  std::string scene_path;
  std::string layout_path;  // in the test's folder
  std::string path_file;    // person script, in the test's folder
};

inline StandingPersonRun WriteStandingPersonRun(const TempDir& dir) {
  using geometry::DegToRad;
  StandingPersonRun run;
  run.scene_path = std::string(VANTAGE_SOURCE_DIR) + "/examples/seed-lab/scene.yaml";
  const geometry::Scene scene = geometry::LoadScene(run.scene_path);
  const layout::Layout layout =
      layout::LayoutFromRailStates(scene, {{"lab", {1.5, DegToRad(25.0), 0.0}},
                                           {"lab", {4.75, DegToRad(25.0), 0.0}},
                                           {"lab", {8.0, DegToRad(25.0), 0.0}},
                                           {"lab", {11.0, DegToRad(25.0), 0.0}}});
  run.layout_path = dir / "layout.json";
  layout::SaveLayout(layout, run.layout_path);
  run.path_file = dir / "stand.yaml";
  WriteFile(run.path_file,
            "start: {x: 1.0, y: 1.75, yaw_deg: 0}\n"
            "actions:\n"
            "  - stand_s: 3\n");
  return run;
}

}  // namespace vantage::cli::testing
