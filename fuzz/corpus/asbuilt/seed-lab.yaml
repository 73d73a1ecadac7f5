# As-built poses of the seed lab's planned layout (asbuilt-example-layout.json,
# `vantage plan examples/seed-lab/scene.yaml`, setcover, 7 cameras), as an
# extrinsic calibration would report them: each camera a few mm and tenths of a
# degree off, two of them beyond the tolerances (cam3 turned 2.8 deg, cam5
# mounted 45 mm low). Every orientation form of docs/asbuilt-format.md appears.
#   vantage verify examples/seed-lab/scene.yaml \
#       examples/seed-lab/asbuilt-example-layout.json examples/seed-lab/asbuilt-example.yaml
version: 1
frame: body
metadata:
  tool: hand-made example (planned poses + perturbations)
  date: 2024-06-11
cameras:
  - id: cam1
    position: [0.008, -0.004, 2.556]
    yaw_pitch_roll_deg: [64.029678, 17.531914, 0.4]
  - id: cam2
    position: [-0.005489, 0.011, 2.546]
    quaternion_wxyz: [0.85393, -0.08934, 0.139608, 0.493287]   # scalar first
  - id: cam3
    position: [0.004, 0.003, 2.548]
    yaw_pitch_roll_deg: [44.541453, 24.855312, 0.2]
  - id: cam4
    frame: optical   # this tool reports the z-forward optical frame
    world_T_camera:
      - [0.918766, 0.092935, -0.383707, 2.977266]
      - [0.393899, -0.281453, 0.875001, 0.005]
      - [-0.026677, -0.955064, -0.295197, 2.559]
      - [0, 0, 0, 1]
  - id: cam5
    position: [2.997, 0.059369, 2.505]
    yaw_pitch_roll_deg: [154.356283, 27.847461, 0.3]
  - id: cam6
    # world-to-camera extrinsics [R | t], p_camera = R p_world + t
    camera_T_world: [-0.348824, -0.881786, -0.317453, 4.873689, 0.930868, -0.365261, -0.008275, -1.528302, -0.108656, -0.298393, 0.948238, -1.074079, 0, 0, 0, 1]
  - id: cam7
    position: [2.98586, 3.494, 2.555]
    yaw_pitch_roll_deg: [-155.153123, 17.265857, 0.7]
