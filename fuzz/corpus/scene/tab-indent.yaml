# The seed lab of Srisamosorn et al. (paper 001): a 3 x 3.5 m area watched by
# Kinects mounted on one rail along the walls. Format: docs/scene-format.md.
version: 1
name: seed-lab
units: {length: m, angle: deg}

# The paper's lab has no obstacles inside the area: the room is empty, so
# occlusion tests would never block anything (see requirements below).
room: {}

rails:
  # The mounting edges of the paper's Figure 6 as the project reads it: an open
  # polyline around the area at 2.55 m, travelled counter-clockwise, so the area
  # is on the left. Length 3 + 3.5 + 3 + 3.23 = 12.73 m (the paper's s range).
  - id: lab
    vertices: [[0, 0], [3, 0], [3, 3.5], [0, 3.5], [0, 0.27]]
    height: 2.55
    closed: false
    inward: left

camera:
  name: kinect-v1
	hfov_deg: 57
  vfov_deg: 43
  depth_min: 0.45
  depth_max: 4.5
  resolution: [640, 480]
  # Placement tolerances of the paper: 2 deg yaw/pitch, 1 deg more for roll,
  # 3 cm translation.
  tolerances: {angle_deg: 2, roll_deg: 1, translation_m: 0.03}
  # The paper's reduced field of view (eq. 5), used instead of the one derived
  # from the tolerances:
  #   0.49 <= x <= 4.37, |y| <= tan(25 deg) x - 0.03, |z| <= tan(18 deg) x - 0.03.
  reduced_fov:
    x_min: 0.49
    x_max: 4.37
    half_h_deg: 25
    half_v_deg: 18
    margin_y: 0.03
    margin_z: 0.03

bounds:
  pitch_deg: [10, 30]
  yaw_offset_deg: [-70, 70]
  readjust: {s_m: 0.5, pitch_deg: 15, yaw_deg: 15}

# 3 x 3.5 m floor, heights 0.7-2.5 m, 0.1 m grid: 31 x 36 x 19 = 21 204 points.
roi:
  step: 0.1
  boxes:
    - {min: [0, 0, 0.7], max: [3, 3.5, 2.5]}

requirements:
  k: 1
  occlusion: false  # nothing to occlude in an empty room
  face:
    enabled: false  # the paper's face-coverage study (eqs. 6-8) when true
    max_angle_deg: 30
    direction_step_deg: 1
    height: 1.6
