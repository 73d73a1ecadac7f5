#pragma once
// The scene of the export and verify CLI tests, as YAML: one rail along two
// walls of a 3 x 3 m room at 2.5 m, the Kinect with the paper's tolerances
// (reduced FOV derived), a 1.2 x 1.2 x 0.6 m ROI that one corner camera covers
// with the reduced FOV (layout/verify tests use the same numbers).

#include <string>

namespace vantage::cli::testing {

inline std::string InstallerSceneText() {
  return R"(version: 1
name: installer-cli
rails:
  - id: wall
    vertices: [[0, 0], [3, 0], [3, 3]]
    height: 2.5
    closed: false
    inward: left
camera:
  name: kinect-v1
  hfov_deg: 57
  vfov_deg: 43
  depth_min: 0.45
  depth_max: 4.5
  tolerances: {angle_deg: 2, roll_deg: 1, translation_m: 0.03}
roi:
  step: 0.1
  boxes:
    - {min: [1.2, 1.0, 0.8], max: [2.4, 2.2, 1.4]}
requirements:
  k: 1
  occlusion: false
)";
}

}  // namespace vantage::cli::testing
