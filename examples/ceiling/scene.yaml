# A 6 x 5 m room, 3 m high, where cameras may hang anywhere on the ceiling or on
# one wall rail whose brackets allow less tilt and turn than the global bounds.
# Format: docs/scene-format.md (`surfaces`, per-rail `bounds`).
version: 1
name: ceiling
units: {length: m, angle: deg}

room:
  boxes:
    - {name: cabinet, min: [4.6, 4.2, 0], max: [6, 5, 1.8]}

# The global bounds: the default of every rail and of wall patches.
bounds:
  pitch_deg: [10, 40]
  yaw_offset_deg: [-70, 70]

rails:
  # Along the south wall (y = 0) at 2.5 m, travelled towards +x: the room is on
  # the left. Its brackets tilt 20-35 deg and turn at most 30 deg either way.
  - id: south
    vertices: [[0.5, 0], [5.5, 0]]
    height: 2.5
    inward: left
    bounds:
      pitch_deg: [20, 35]
      yaw_offset_deg: [-30, 30]

surfaces:
  # The ceiling at 3 m: cameras anywhere on a 1 m grid (x and y are the surface
  # coordinates), looking down 60-90 deg, turned up to 90 deg from +x.
  - id: ceiling
    ceiling: {xy: [[0, 0], [6, 0], [6, 5], [0, 5]], z: 3.0}
    spacing_m: 1.0
    bounds:
      pitch_deg: [60, 90]
      yaw_offset_deg: [-90, 90]

camera:
  name: kinect-v1
  hfov_deg: 57
  vfov_deg: 43
  depth_min: 0.45
  depth_max: 4.5
  tolerances: {angle_deg: 2, roll_deg: 1, translation_m: 0.03}

# The floor area in front of the cabinet, 0.5-1.2 m high, on a 0.2 m grid.
roi:
  step: 0.2
  boxes:
    - {min: [1, 1, 0.5], max: [5, 4, 1.2]}

requirements:
  k: 1
  occlusion: true
