# The L-shaped office of examples/l-office/scene.yaml written by hand, the way
# it had to be before room.shell and roi.from_room: walls, floor and ceiling as
# eight 0.1 m boxes outside the L, the ROI as a polygon 0.3 m inside the walls
# (a circumscribed 8-segment arc around the inner corner), and each obstacle's
# 0.2 m clearance as two exclusion boxes stepped to follow the rounded corners
# on this grid (cell offsets 0.05 and 0.15 m from an obstacle edge). Acceptance
# test data: the ROI must equal the shell scene's point for point.
version: 1
name: l-office-by-hand
units: {length: m, angle: deg}

room:
  boxes:
    - {name: wall-south, min: [-0.1, -0.1, 0], max: [7.1, 0, 2.8]}
    - {name: wall-east, min: [7, -0.1, 0], max: [7.1, 3.6, 2.8]}
    - {name: wall-inner-south, min: [3.5, 3.5, 0], max: [7.1, 3.6, 2.8]}
    - {name: wall-inner-east, min: [3.5, 3.5, 0], max: [3.6, 6.1, 2.8]}
    - {name: wall-north, min: [-0.1, 6, 0], max: [3.6, 6.1, 2.8]}
    - {name: wall-west, min: [-0.1, -0.1, 0], max: [0, 6.1, 2.8]}
    - {name: floor, min: [-0.1, -0.1, -0.1], max: [7.1, 6.1, 0]}
    - {name: ceiling, min: [-0.1, -0.1, 2.8], max: [7.1, 6.1, 2.9]}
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
  step: 0.1
  origin: [0.05, 0.05, 0.5]
  polygons:
    - xy: [[0.3, 0.3], [6.7, 0.3], [6.7, 3.2], [3.5, 3.2],
           [3.47045, 3.2], [3.41249, 3.21153], [3.35790, 3.23414], [3.30876, 3.26697],
           [3.26697, 3.30876], [3.23414, 3.35790], [3.21153, 3.41249], [3.2, 3.47045],
           [3.2, 3.5], [3.2, 5.7], [0.3, 5.7]]
      z: [0.5, 2]
  exclude:
    - {min: [1.4, 1.5, 0], max: [2.2, 2.1, 2.8]}   # pillar
    - {min: [1.5, 1.4, 0], max: [2.1, 2.2, 2.8]}
    - {min: [0, 3.7, 0], max: [0.6, 5.1, 2.8]}     # shelf
    - {min: [0, 3.6, 0], max: [0.5, 5.2, 2.8]}
    - {min: [4.3, 0.9, 0], max: [5.9, 1.9, 2.8]}   # table
    - {min: [4.4, 0.8, 0], max: [5.8, 2.0, 2.8]}

requirements:
  k: 1
  occlusion: true
