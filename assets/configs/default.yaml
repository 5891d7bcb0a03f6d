# The default trial (`haptel run` with no CONFIG): the paper's task on a simulated cluttered table.
# Simulated UR5 + soft hand (Bullet), a recorded operator reaching past the foam wall to the hidden ball
# (the hand pushes the wall aside: the forearm armband buzzes), closing the hand and lifting the ball: the
# trial ends in success after ~11 s. Two virtual armbands. Swap the robot with one line
# (backend: {plugin: ur_rtde, ...}).
description: "Paper Sec. IV: grasp the ball hidden among soft obstacles (target A), recorded operator"
backend:
  plugin: bullet
  period_s: 0.008            # UR5 CB3: 125 Hz
input:
  plugin: recorded_poses
  file: recordings/grasp_lift.csv
haptics:
  - plugin: virtual_armband  # sites forearm (hand/wrist contacts) and upper_arm (arm contacts)
    period_s: 0.2            # paper: a 4-byte packet every 200 ms
scene: scenes/soft_target_a.yaml
estimation:
  # The paper's static estimator (the schema default) reads the arm's inertial torques as contacts when
  # the robot accelerates; the momentum observer does not. `--set estimation.estimator=static` for the paper.
  estimator: momentum_observer
robot:
  urdf: urdf/ur5.urdf
run:
  duration_s: 30
  seed: 1
