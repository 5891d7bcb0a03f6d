// The study's design: every cell of feedback x environment x target x repetition once per subject, in an
// order randomised per subject and fixed by the seed; the same person (subject seed) in every
// condition; W and N differing only in the frames' delivery; trials.csv read back as written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "study/study_spec.hpp"
#include "study/trial_table.hpp"

namespace st = haptel::study;
namespace fs = std::filesystem;

namespace {
st::StudySpec paper() {
  return st::load_study(std::string(HAPTEL_SOURCE_DIR) + "/assets/studies/paper.yaml",
                        std::string(HAPTEL_SOURCE_DIR) + "/assets");
}
std::string value_of(const std::vector<std::string>& overrides, const std::string& key) {
  for (const auto& o : overrides)
    if (o.rfind(key + "=", 0) == 0) return o.substr(key.size() + 1);
  return "";
}
}  // namespace

TEST(StudyDesign, ThePapersDesignHasEveryCellOncePerSubjectAndRepetition) {
  const auto spec = paper();
  EXPECT_EQ(spec.subjects, 12);
  const auto trials = st::expand_design(spec, {});
  ASSERT_EQ(trials.size(), 12u * 8u * 2u);
  std::map<int, std::set<std::string>> cells;
  for (const auto& t : trials)
    EXPECT_TRUE(cells[t.subject].insert(t.feedback + t.environment + t.target + std::to_string(t.repetition)).second);
  for (const auto& [subject, set] : cells) EXPECT_EQ(set.size(), 16u) << subject;
}

TEST(StudyDesign, OrderIsRandomisedPerSubjectAndFixedByTheSeed) {
  const auto spec = paper();
  const auto a = st::expand_design(spec, {}), b = st::expand_design(spec, {});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].dir, b[i].dir);
  std::vector<std::string> first, second;
  for (const auto& t : a) {
    if (t.subject == 1) first.push_back(t.feedback + t.environment + t.target + std::to_string(t.repetition));
    if (t.subject == 2) second.push_back(t.feedback + t.environment + t.target + std::to_string(t.repetition));
  }
  EXPECT_NE(first, second);  // two subjects, two orders
  auto other = spec;
  other.seed = 2;
  EXPECT_NE(st::expand_design(other, {})[0].dir + st::expand_design(other, {})[1].dir, a[0].dir + a[1].dir);
}

TEST(StudyDesign, TheSamePersonInEveryConditionAndWNDifferOnlyInTheFramesDelivery) {
  const auto trials = st::expand_design(paper(), {});
  std::map<int, std::set<std::string>> people;
  for (const auto& t : trials) {
    people[t.subject].insert(value_of(t.overrides, "input.subject_seed"));
    EXPECT_EQ(value_of(t.overrides, "run.feedback_to_operator"), t.feedback == "W" ? "true" : "false");
  }
  for (const auto& [subject, seeds] : people) EXPECT_EQ(seeds.size(), 1u) << subject;
  EXPECT_NE(*people[1].begin(), *people[2].begin());
  // Drop the delivery key and the trial seed: a W trial's overrides equal its N twin's.
  auto key_of = [](const st::PlannedTrial& t) {
    std::vector<std::string> rest;
    for (const auto& o : t.overrides)
      if (o.rfind("run.feedback_to_operator=", 0) != 0 && o.rfind("run.seed=", 0) != 0) rest.push_back(o);
    return rest;
  };
  for (const auto& w : trials) {
    if (w.feedback != "W") continue;
    const auto twin = std::find_if(trials.begin(), trials.end(), [&](const st::PlannedTrial& n) {
      return n.feedback == "N" && n.subject == w.subject && n.environment == w.environment && n.target == w.target &&
             n.repetition == w.repetition;
    });
    ASSERT_NE(twin, trials.end());
    EXPECT_EQ(key_of(w), key_of(*twin));
  }
}

TEST(StudyDesign, AStudyFileErrorNamesTheFileAndLine) {
  const fs::path p = fs::temp_directory_path() / "haptel_bad_study.yaml";
  {
    std::ofstream(p) << "name: x\ntrial_config: " << HAPTEL_SOURCE_DIR
                     << "/assets/configs/study_trial.yaml\nsubjects: 0\n";
  }
  try {
    st::load_study(p.string(), std::string(HAPTEL_SOURCE_DIR) + "/assets");
    FAIL() << "accepted subjects: 0";
  } catch (const st::StudyError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ":3: subjects"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

TEST(TrialsCsv, ReadsBackWhatItWrote) {
  st::TrialRecord r;
  r.subject = 3, r.order = 7, r.feedback = "N", r.environment = "hard", r.target = "B", r.repetition = 2, r.seed = 99;
  r.outcome = "protective_stop", r.stop_cause = "joint 2 torque 45.1 N·m > 42, \"external\"";
  r.max_tau_k_norm = 12.5, r.max_f_w_norm = 31.25, r.true_max_tau_k_norm = 11, r.gt_arm_contacts = 2,
  r.gt_hand_contacts = 5;
  r.dir = "trials/s03/007_HN_B_r2";
  const fs::path p = fs::temp_directory_path() / "haptel_trials_rt.csv";
  st::write_trials_csv(p.string(), {r});
  const auto back = st::read_trials_csv(p.string());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].stop_cause, "joint 2 torque 45.1 N·m > 42, 'external'");
  EXPECT_EQ(back[0].completion_time_s, -1);
  EXPECT_EQ(back[0].true_max_f_w_norm, -1);
  EXPECT_DOUBLE_EQ(back[0].max_f_w_norm, 31.25);
  EXPECT_EQ(back[0].gt_hand_contacts, 5);
  EXPECT_EQ(back[0].dir, r.dir);
  fs::remove(p);
}
