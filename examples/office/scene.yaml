# An L-shaped office (8 x 4 m wing plus a 4 x 3 m wing) with a pillar, a rotated
# cabinet, a corner shelf and a table mesh; cameras on a wall rail and on a
# closed rail around the pillar. Format: docs/scene-format.md.
#
#   y
#   7 +-----------+
#     |shelf      |
#     |   table   |
#   4 |           +-----------------+
#     |    [] pillar     <> cabinet |
#     |                         [no-go]
#   0 +-----------------------------+ x
#     0           4                 8
version: 1
name: office
units: {length: m, angle: deg}

room:
  boxes:
    # Walls, 0.2 m thick, outside the floor polygon; 3 m high.
    - {name: wall-south, min: [-0.2, -0.2, 0], max: [8.2, 0, 3]}
    - {name: wall-east, min: [8, 0, 0], max: [8.2, 4.2, 3]}
    - {name: wall-inner-north, min: [4.2, 4, 0], max: [8, 4.2, 3]}
    - {name: wall-inner-east, min: [4, 4, 0], max: [4.2, 7.2, 3]}
    - {name: wall-north, min: [-0.2, 7, 0], max: [4, 7.2, 3]}
    - {name: wall-west, min: [-0.2, 0, 0], max: [0, 7, 3]}
    - {name: pillar, center: [2, 2, 1.5], size: [0.4, 0.4, 3]}
    - {name: cabinet, center: [6.2, 2.6, 0.6], size: [1.2, 0.5, 1.2], yaw_deg: 30}
  prisms:
    # An L-shaped corner shelf, 1.8 m high.
    - name: shelf
      xy: [[0, 6.2], [0.4, 6.2], [0.4, 6.6], [1.6, 6.6], [1.6, 7], [0, 7]]
      z: [0, 1.8]
  meshes:
    - {name: table, file: table.obj, translate: [2.2, 5.2, 0], yaw_deg: 90}

rails:
  # Along the walls, 5 cm off them, counter-clockwise: the room is on the left.
  # Open: the west wall has windows.
  - id: walls
    vertices: [[0.05, 0.05], [7.95, 0.05], [7.95, 3.95], [3.95, 3.95], [3.95, 6.95],
               [0.05, 6.95]]
    height: 2.6
    closed: false
    inward: left
  # Around the pillar, counter-clockwise: the pillar is on the left, the room on
  # the right.
  - id: pillar
    vertices: [[1.75, 1.75, 2.4], [2.25, 1.75, 2.4], [2.25, 2.25, 2.4], [1.75, 2.25, 2.4]]
    closed: true
    inward: right
    corner_zone_m: 0.05

camera:
  # A time-of-flight camera (narrow mode); the reduced FOV is derived from the
  # tolerances.
  name: tof-nfov
  hfov_deg: 75
  vfov_deg: 65
  depth_min: 0.5
  depth_max: 3.86
  resolution: [640, 576]
  tolerances: {angle_deg: 2, roll_deg: 1, translation_m: 0.03}

bounds:
  pitch_deg: [0, 45]
  yaw_offset_deg: [-80, 80]
  readjust: {s_m: 0.5, pitch_deg: 15, yaw_deg: 15}

roi:
  step: 0.2
  polygons:
    - xy: [[0, 0], [8, 0], [8, 4], [4, 4], [4, 7], [0, 7]]
      z: [0.6, 2.0]
  exclude:
    # Behind the door swing: nobody needs to be tracked there.
    - {name: door-swing, min: [7, 0, 0], max: [8, 1, 3]}
    # Under the table top (0.75 m): no camera above can see there, nor need to.
    - {name: under-table, min: [1.85, 4.6, 0], max: [2.55, 5.8, 0.75]}

requirements:
  k: 1
  occlusion: true
