metadata: {tool: a, tool: b}
cameras:
  - id: a
    position: [!!str 57, 0, 0]
    yaw_pitch_roll_deg: [0, 0, 0]
