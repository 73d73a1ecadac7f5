# An L-shaped office (7 x 3.5 m plus 3.5 x 2.5 m) with a pillar, a shelf and a
# table; three wall rails; occlusion on. Written with the room shell and an ROI
# from the room: no wall boxes, no hand-made ROI polygon. The same room written
# by hand (wall boxes, a 15-vertex ROI polygon, six exclusion boxes) is
# tests/data/l-office-by-hand.yaml; both give the same ROI points and plan.
# Format: docs/scene-format.md.
#
#   y
#   6 +--------+
#     |        |
#     |shelf   |
# 3.5 |        +-----------------+
#     |  []pillar     table      |
#   0 +--------------------------+ x
#     0       3.5                7
version: 1
name: l-office
units: {length: m, angle: deg}

room:
  shell:
    floor: [[0, 0], [7, 0], [7, 3.5], [3.5, 3.5], [3.5, 6], [0, 6]]
    ceiling: 2.8
  boxes:
    - {name: pillar, min: [1.6, 1.6, 0], max: [2, 2, 2.8]}
    - {name: shelf, min: [0, 3.8, 0], max: [0.4, 5, 2]}
    - {name: table, min: [4.5, 1, 0], max: [5.7, 1.8, 0.75]}

rails:
  # Three wall rails on the walls themselves (the shell's walls do not hide a
  # camera mounted on them), 0.2 m below the ceiling, travelled
  # counter-clockwise: the room is on the left.
  - id: south-east
    vertices: [[0, 0], [7, 0], [7, 3.5]]
    height: 2.6
    inward: left
  - id: inner
    vertices: [[7, 3.5], [3.5, 3.5], [3.5, 6]]
    height: 2.6
    inward: left
  - id: north-west
    vertices: [[3.5, 6], [0, 6], [0, 0]]
    height: 2.6
    inward: left

camera:
  name: kinect-v1
  hfov_deg: 57
  vfov_deg: 43
  depth_min: 0.45
  depth_max: 4.5
  resolution: [640, 480]
  tolerances: {angle_deg: 2, roll_deg: 1, translation_m: 0.03}
  reduced_fov:             # the paper's eq. 5
    x_min: 0.49
    x_max: 4.37
    half_h_deg: 25
    half_v_deg: 18
    margin_y: 0.03
    margin_z: 0.03

roi:
  # The floor 0.3 m from every wall and 0.2 m from every obstacle's footprint,
  # 0.5 - 2 m high, on a grid centred in 0.1 m cells (x, y = 0.05 + 0.1 i).
  step: 0.1
  origin: [0.05, 0.05, 0.5]
  from_room: {clearance_m: 0.3, obstacle_clearance_m: 0.2, z: [0.5, 2]}

requirements:
  k: 1
  occlusion: true
