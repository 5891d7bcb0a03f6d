# One trial of the simulated study (assets/studies/paper.yaml sets the scene, the subject, the seed and
# whether the armband frames reach the operator): the simulated UR5 + soft hand (Bullet) teleoperated by
# a synthetic operator who wears two armbands and watches the wrist camera's picture. Run one alone:
#   haptel run assets/configs/study_trial.yaml --set scene=scenes/hard_target_a.yaml --set input.subject_seed=3
description: "Paper Sec. IV: one trial of the study, synthetic operator (plugins/input_operator)"
backend:
  plugin: bullet
  period_s: 0.008            # UR5 CB3: 125 Hz
input:
  plugin: synthetic_operator
  subject_seed: 1
  # What the participant knew of target A before the trial: the ball behind the wall, front right; the
  # route goes down in front of the wall and along it (the study file sets target B's).
  route_B: "0.60,0.14,0.20"
haptics:
  - plugin: virtual_armband  # sites forearm (hand/wrist contacts) and upper_arm (arm contacts)
    period_s: 0.2            # paper: a 4-byte packet every 200 ms
scene: scenes/soft_target_a.yaml
estimation:
  estimator: momentum_observer
safety:
  # The paper's failure rule is the UR's own protective stop (Sec. IV-D): haptel's earlier stop at 80 %
  # of those limits would count trials as failed that the paper's robot let go on.
  soft_ee_force_limit: 150
  soft_joint_torque_limit: [42, 42, 42, 10, 10, 10]
robot:
  urdf: urdf/ur5.urdf
run:
  duration_s: 90
  seed: 1
  log_every: 2               # 62.5 Hz rows: a 192-trial study stays a few hundred MB
