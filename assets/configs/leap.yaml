# The default trial with you as the operator: a Leap Motion tracks your hand (the Ultraleap service's
# WebSocket on 127.0.0.1:6437, or LeapC when installed; plugins/input_leap/README.md), the space key is
# the clutch (hold it to move the robot), the simulated UR5 + soft hand reaches into the paper's cluttered
# table, and two virtual armbands show what the real ones would buzz. Realtime, paced to the wall clock.
#   haptel run assets/configs/leap.yaml --out out/leap
# Check the tracker first: haptel input show assets/configs/leap.yaml --realtime
description: "Paper Sec. IV with a live operator: Leap Motion + space-key clutch, simulated robot"
backend:
  plugin: bullet
  period_s: 0.008            # UR5 CB3: 125 Hz
input:
  plugin: leap
  host: 127.0.0.1
  port: 6437
  hand: right
  clutch_source: key
haptics:
  - plugin: virtual_armband  # sites forearm (hand/wrist contacts) and upper_arm (arm contacts)
    period_s: 0.2            # paper: a 4-byte packet every 200 ms
scene: scenes/soft_target_a.yaml
estimation:
  estimator: momentum_observer
robot:
  urdf: urdf/ur5.urdf
run:
  mode: realtime
  duration_s: 300
  seed: 1
clutch:
  source: key
