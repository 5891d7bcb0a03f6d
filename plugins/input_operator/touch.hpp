// The operator's sense of touch: the armband frames as a person feels them. A motor below the person's
// detection threshold is not felt; a felt motor is told apart from the other seven at the rate of a
// confusion matrix (the paper's discrimination test: 92 % correct); what was felt reaches the person's
// decisions one reaction time after the frame.
#pragma once

#include <Eigen/Core>
#include <array>
#include <deque>
#include <random>

#include "haptel/input_abi.h"

namespace haptel::op {

enum Site { kForearm = 0, kUpperArm = 1 };

// Row: the motor that vibrated (forearm 1-4, then upper arm 1-4); column: the motor the person names.
using Confusion = std::array<std::array<double, 8>, 8>;
Confusion paper_confusion(double correct = 0.92);  // the rest spread evenly over the other seven

struct TouchPercept {
  double t_s = 0;                                    // when it reaches the decisions (frame time + reaction time)
  double frame_t_s = 0;                              // when the frame was sent
  int site = kForearm;                               // the band the person believes vibrated
  bool felt = false;                                 // some motor of this band felt
  double intensity = 0;                              // the strongest felt motor, of full scale
  Eigen::Vector2d push_E = Eigen::Vector2d::Zero();  // felt direction in the robot hand's x-y, unit or zero
};

class Touch {
 public:
  // `motor_dirs_E`: the direction of E each motor stands for as worn (paper: +x, -x, +y, -y).
  Touch(double detection_threshold, double reaction_s, const Confusion& confusion,
        std::array<Eigen::Vector2d, 4> motor_dirs_E, uint64_t seed);

  void feel(const haptel_haptic_frame& frame);
  // The next percept due by t_s, oldest first.
  bool next(double t_s, TouchPercept& out);

 private:
  int perceived_motor(int true_motor);

  double threshold_, reaction_s_;
  Confusion cumulative_;
  std::array<Eigen::Vector2d, 4> dirs_;
  std::mt19937_64 rng_;
  std::deque<TouchPercept> due_;
};

}  // namespace haptel::op
