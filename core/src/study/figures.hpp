// The simulated study's figures, drawn like the paper's: Fig. 9 (the four metrics over the four
// conditions) and Fig. 10 (the hand's path through the obstacles in one soft and one hard trial).
// Each figure is written twice, as an SVG (text stays text, so it can be edited and searched) and as a
// PNG. PLplot keeps global state, so the functions serialise themselves; they are safe to call
// repeatedly and from several threads, and leave any PLplot stream the caller has open untouched.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "study/trial_record.hpp"

namespace haptel::study {

// Writes dir/fig9.svg and dir/fig9.png: (a) success rate, (b) max‖τ_k‖, (c) max‖f_w‖, (d) completion
// time of the successful trials, over SW SN HW HN. Trials of one subject and condition are averaged
// first (as the paper did); bars are the mean over subjects, error bars their SD, dots each subject's
// mean. A condition without data is drawn empty. Throws std::runtime_error naming the file on failure.
void write_fig9(const std::vector<TrialRecord>& trials, const std::string& dir);

// A contact the operator felt, where the robot touched: channel 1 is the forearm armband (a contact of
// the hand/wrist), channel 2 the upper-arm armband (a contact of the arm links). Others are not drawn.
struct FigContact {
  std::array<double, 3> p_B{};  // m, base frame B
  int channel = 1;
};

// One trial of Fig. 10: the hand's path and the contacts, all in the base frame B (m).
struct Fig10Trial {
  std::string title;
  std::vector<std::array<double, 3>> path_B;
  std::vector<FigContact> contacts;
};

// An obstacle as the scene places it: xyz is the centre of the shape (m, frame B), yaw its rotation
// about B's z axis (rad). A cylinder's axis is along z.
struct FigObstacle {
  std::string name;
  std::string shape;             // "box" | "cylinder" | "sphere"
  std::array<double, 3> size{};  // box: x y z extents; cylinder: radius, length, 0; sphere: radius, 0, 0
  std::array<double, 3> xyz{};
  double yaw = 0;
  bool soft = false;
};

// Writes dir/fig10.svg and dir/fig10.png: for each trial a top view (x–y) and a side view (x–z) at
// equal axis scale, with the hand's path, the obstacles' outlines and the contacts marked by armband.
// Throws std::runtime_error naming the file on failure.
void write_fig10(const Fig10Trial& soft, const Fig10Trial& hard, const std::vector<FigObstacle>& obstacles_soft,
                 const std::vector<FigObstacle>& obstacles_hard, const std::string& dir);

// One column of a path figure: a trial and the obstacles of its scene, its panels' titles starting with
// `label` (e.g. "(a) ").
struct PathColumn {
  const Fig10Trial* trial;
  const std::vector<FigObstacle>* obstacles;
  std::string label;
};

// Fig. 10's drawing for any number of trials side by side: dir/stem.svg (and .png when `png`).
void write_path_figure(const std::vector<PathColumn>& columns, const std::string& dir, const std::string& stem,
                       bool png);

}  // namespace haptel::study
