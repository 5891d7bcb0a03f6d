# The paper's experiment (Sec. IV), simulated: 12 synthetic participants, feedback {W, N} x environment
# {soft, hard} x target {A, B}, each condition repeated, in an order randomised per subject. A trial
# succeeds when the ball is grasped and lifted (held >= 5 cm up for 1 s), fails when the robot goes into
# protective stop. W and N differ only in whether the armband frames reach the operator
# (run.feedback_to_operator); the estimator and the virtual armbands' logs run the same in both.
#   haptel study run assets/studies/paper.yaml --out study --jobs 2
name: paper
description: "Bimbo et al. Sec. IV: grasp the ball hidden among soft or hard obstacles, with and without the armbands"
trial_config: ../configs/study_trial.yaml
subjects: 12
repetitions: 2
seed: 1
duration_s: 60
feedback: [W, N]
environments:
  soft: {A: scenes/soft_target_a.yaml, B: scenes/soft_target_b.yaml}
  hard: {A: scenes/hard_target_a.yaml, B: scenes/hard_target_b.yaml}
# What the participants knew of each target before the trial (the rendering shows the ball's approximate
# location; the table's layout was in front of them): for A, down beside the wall that hides the ball,
# then along it to the ball (the hand pushes the wall aside, as the paper's participants did); for B,
# whose wall lies across the way, over the wall and down behind it. Points are where the hand's grasp
# centre goes, in the robot base frame B, m.
targets:
  A: {input.route_B: "0.60,0.14,0.20"}
  B: {input.route_B: "0.50,0.05,0.20"}
