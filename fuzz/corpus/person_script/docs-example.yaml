start: {x: 0.5, y: 1.75, yaw_deg: 0}
walk_speed_mps: 1.0
turn_rate_deg_s: 90
body: {height_m: 1.75}
actions:
  - walk_to: [1.5, 0.6]
  - turn_to_deg: 90
  - stand_s: 3
  - raise_hand: right
