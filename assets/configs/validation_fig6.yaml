# The paper's validation of the contact estimator (Sec. III-B.4, Fig. 6) on the simulated UR5: the robot
# holds still (the operator's hand rests, clutch released) while the scene hangs a 2 kg weight on the
# forearm link from 2 s to 8 s and a 1 kg weight on the hand from 5 s to 11 s. Expected, as in the
# paper: the upper-arm armband alone (2-5 s), both (5-8 s), the forearm armband alone (8-11 s), then
# neither. `haptel report OUT --html` plots it like Fig. 6.
description: "Paper Fig. 6: weights on the arm, then on the hand; the two channels tell them apart"
backend:
  plugin: bullet
  period_s: 0.008
input:
  plugin: recorded_poses
  file: recordings/still.csv
haptics:
  - plugin: virtual_armband
    period_s: 0.2
scene: scenes/validation_fig6.yaml
estimation:
  estimator: momentum_observer
run:
  duration_s: 13
  seed: 1
