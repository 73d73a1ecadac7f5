start: {x: 0.5, y: 1.75}
actions:
  - stand_s: 1e308
  - walk_to: [2, 0.6]
    speed_mps: 1e-300
  - raise_hand: left
    hold_s: 2
  - turn_to_deg: 90
