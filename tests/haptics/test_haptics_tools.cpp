// Logic of `haptel haptics test|discrimination` (core/src/haptics_tools): the wiring pattern, the
// stimulus draw, the answer keys, scoring and CSVs against hand-worked values; and one run through the
// real plug-in loading (a trial config naming the virtual_armband .so) checked through its haptics.csv.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "haptics_tools/discrimination.hpp"
#include "haptics_tools/haptic_rig.hpp"
#include "haptics_tools/wiring_test.hpp"

namespace {

namespace fs = std::filesystem;
namespace ht = haptel::haptics_tools;

const std::vector<ht::SiteRef> kTwoArmbands = {{"forearm", 4, 200'000'000}, {"upper_arm", 4, 200'000'000}};

// Records frames on a simulated clock: sleep_until_ns jumps the clock, so the tests take no wall time.
class RecordingOutput final : public ht::HapticOutput {
 public:
  explicit RecordingOutput(std::vector<ht::SiteRef> sites) : sites_(std::move(sites)) {}
  const std::vector<ht::SiteRef>& sites() const override { return sites_; }
  void write(std::size_t site, const ht::Motors& m) override { frames.push_back({now_, site, m}); }
  int64_t now_ns() const override { return now_; }
  void sleep_until_ns(int64_t t) override { now_ = std::max(now_, t); }
  struct Frame {
    int64_t t;
    std::size_t site;
    ht::Motors m;
  };
  std::vector<Frame> frames;

 private:
  std::vector<ht::SiteRef> sites_;
  int64_t now_ = 0;
};

TEST(HapticsWiringTest, PulsesEachMotorAloneThenAll) {
  const auto steps = ht::wiring_test_pattern(kTwoArmbands, {0.7, 0.5, 0.25});
  ASSERT_EQ(steps.size(), 2u * 8 + 2);
  for (std::size_t k = 0; k < 8; ++k) {
    const auto& pulse = steps[2 * k];
    const std::size_t site = k / 4, motor = k % 4;
    EXPECT_EQ(pulse.label,
              std::string(site == 0 ? "forearm" : "upper_arm") + " motor " + std::to_string(motor + 1) + " of 4");
    EXPECT_DOUBLE_EQ(pulse.duration_s, 0.5);
    for (std::size_t s = 0; s < 2; ++s)
      for (std::size_t m = 0; m < 4; ++m)
        EXPECT_DOUBLE_EQ(pulse.values[s][m], (s == site && m == motor) ? 0.7 : 0.0) << pulse.label;
    const auto& pause = steps[2 * k + 1];
    EXPECT_EQ(pause.label, "");
    EXPECT_DOUBLE_EQ(pause.duration_s, 0.25);
    for (const auto& v : pause.values) EXPECT_EQ(v, ht::Motors{});
  }
  EXPECT_EQ(steps[16].label, "all motors of all armbands");
  for (const auto& v : steps[16].values) EXPECT_EQ(v, (ht::Motors{0.7, 0.7, 0.7, 0.7}));
  for (const auto& v : steps[17].values) EXPECT_EQ(v, ht::Motors{});
  EXPECT_THROW(ht::wiring_test_pattern(kTwoArmbands, {1.5, 0.5, 0.2}), std::invalid_argument);
}

TEST(HapticsWiringTest, HoldRefreshesEverySitePeriod) {
  // A 0.5 s pulse on 0.2 s sites: frames at 0, 0.2, 0.4 s (the firmware would time out after 0.5 s).
  RecordingOutput out({{"forearm", 4, 200'000'000}, {"upper_arm", 4, 100'000'000}});
  ht::hold(out, {{1, 0, 0, 0}, {0, 1, 0, 0}}, 0.5);
  std::vector<int64_t> fa, ua;
  for (const auto& f : out.frames) (f.site == 0 ? fa : ua).push_back(f.t);
  EXPECT_EQ(fa, (std::vector<int64_t>{0, 200'000'000, 400'000'000}));
  EXPECT_EQ(ua, (std::vector<int64_t>{0, 100'000'000, 200'000'000, 300'000'000, 400'000'000}));
  for (const auto& f : out.frames) EXPECT_EQ(f.m, (f.site == 0 ? ht::Motors{1, 0, 0, 0} : ht::Motors{0, 1, 0, 0}));
}

TEST(HapticsDiscrimination, StimuliAreSeededAndCoverEveryMotorEvenly) {
  EXPECT_EQ(ht::draw_stimuli(kTwoArmbands, 50, 7), ht::draw_stimuli(kTwoArmbands, 50, 7));
  EXPECT_NE(ht::draw_stimuli(kTwoArmbands, 50, 7), ht::draw_stimuli(kTwoArmbands, 50, 8));
  // 8000 draws over 8 cells: 1000 expected each, binomial sd ~30; a biased mapping (e.g. modulo of a
  // narrow range, or one armband favoured) falls far outside +-150.
  std::map<std::pair<std::size_t, uint32_t>, int> counts;
  for (const auto& s : ht::draw_stimuli(kTwoArmbands, 8000, 1)) ++counts[{s.site, s.motor}];
  ASSERT_EQ(counts.size(), 8u);
  for (const auto& [cell, n] : counts) {
    EXPECT_GT(n, 850) << cell.first << ":" << cell.second;
    EXPECT_LT(n, 1150) << cell.first << ":" << cell.second;
  }
  // A random armband first, then a random motor of it: a 1-motor armband gets half the stimuli.
  const std::vector<ht::SiteRef> uneven = {{"forearm", 4, 0}, {"upper_arm", 1, 0}};
  int upper = 0;
  for (const auto& s : ht::draw_stimuli(uneven, 4000, 3)) upper += s.site == 1;
  EXPECT_GT(upper, 1800);
  EXPECT_LT(upper, 2200);
}

TEST(HapticsDiscrimination, AnswerKeys) {
  using K = ht::ParsedAnswer;
  auto parse = [](const char* s) { return ht::parse_answer(s, kTwoArmbands); };
  EXPECT_EQ(parse("f3").kind, K::Answer);
  EXPECT_EQ(parse("f3").answer, (ht::Stimulus{0, 2}));
  EXPECT_EQ(parse("3F").answer, (ht::Stimulus{0, 2}));
  EXPECT_EQ(parse(" u 1 ").answer, (ht::Stimulus{1, 0}));
  EXPECT_EQ(parse("u-4").answer, (ht::Stimulus{1, 3}));
  EXPECT_EQ(parse("r").kind, K::Replay);
  EXPECT_EQ(parse("Q").kind, K::Quit);
  EXPECT_EQ(parse("3").kind, K::Invalid);
  EXPECT_NE(parse("3").problem.find("which armband? (f = forearm, u = upper_arm)"), std::string::npos);
  EXPECT_EQ(parse("f5").kind, K::Invalid);
  EXPECT_NE(parse("f5").problem.find("which motor? (1 to 4)"), std::string::npos);
  EXPECT_EQ(parse("f").kind, K::Invalid);
  EXPECT_EQ(parse("x3").kind, K::Invalid);
  EXPECT_EQ(parse("f3u").kind, K::Invalid);
  EXPECT_EQ(parse("").kind, K::Invalid);
  // One armband: the number alone.
  EXPECT_EQ(ht::parse_answer("2", {{"upper_arm", 4, 0}}).answer, (ht::Stimulus{0, 1}));
  EXPECT_THROW(ht::site_letters({{"forearm", 4, 0}, {"finger", 4, 0}}), std::invalid_argument);
}

TEST(HapticsDiscrimination, ScoreCountsPresentedAgainstAnswered) {
  // 4 trials: 2 fully right, 1 right armband wrong motor, 1 wrong armband.
  const std::vector<ht::TrialRecord> trials = {
      {1, {0, 0}, {0, 0}, 0.1}, {2, {0, 1}, {0, 2}, 0.1}, {3, {1, 3}, {1, 3}, 0.1}, {4, {1, 0}, {0, 0}, 0.1}};
  const auto r = ht::score(kTwoArmbands, trials);
  ASSERT_EQ(r.labels.size(), 8u);
  EXPECT_EQ(r.labels[0], "forearm:1");
  EXPECT_EQ(r.labels[7], "upper_arm:4");
  EXPECT_DOUBLE_EQ(r.percent_correct(), 50.0);
  EXPECT_DOUBLE_EQ(r.percent_armband_correct(), 75.0);
  int total = 0;
  for (const auto& row : r.confusion)
    for (int c : row) total += c;
  EXPECT_EQ(total, 4);
  EXPECT_EQ(r.confusion[0][0], 1);  // forearm:1 -> forearm:1
  EXPECT_EQ(r.confusion[1][2], 1);  // forearm:2 -> forearm:3
  EXPECT_EQ(r.confusion[7][7], 1);  // upper_arm:4 -> upper_arm:4
  EXPECT_EQ(r.confusion[4][0], 1);  // upper_arm:1 -> forearm:1
}

TEST(HapticsDiscrimination, SessionVibratesTheDrawnMotorAndScoresTheAnswers) {
  RecordingOutput out(kTwoArmbands);
  ht::DiscriminationOptions o;
  o.trials = 3;
  o.seed = 42;
  o.intensity = 0.8;
  o.on_s = 0.3;
  const auto expected = ht::draw_stimuli(kTwoArmbands, 3, 42);
  auto key = [](const ht::Stimulus& s) { return std::string(s.site == 0 ? "f" : "u") + std::to_string(s.motor + 1); };
  // Trial 1 right; trial 2: a typo, then a replay, then right; trial 3: the wrong armband.
  const ht::Stimulus wrong{1 - expected[2].site, expected[2].motor};
  std::istringstream in(key(expected[0]) + "\nzz\nr\n" + key(expected[1]) + "\n" + key(wrong) + "\n");
  std::ostringstream said;
  const auto r = ht::run_discrimination(out, in, said, o);
  ASSERT_EQ(r.trials.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r.trials[i].presented, expected[i]);
  EXPECT_TRUE(r.trials[0].correct());
  EXPECT_TRUE(r.trials[1].correct());
  EXPECT_FALSE(r.trials[2].correct());
  EXPECT_NEAR(r.percent_correct(), 200.0 / 3.0, 1e-9);
  EXPECT_NE(said.str().find("could not read 'zz'"), std::string::npos) << said.str();

  // Every non-zero frame drives exactly one motor at the intensity; each off -> on transition of the
  // frame rounds (both sites share a period, so hold() writes them in pairs) is one vibration. Trial 2
  // vibrated twice (the replay).
  ASSERT_EQ(out.frames.size() % 2, 0u);
  std::vector<ht::Stimulus> vibrated;
  bool was_on = false;
  for (std::size_t i = 0; i < out.frames.size();) {
    std::vector<ht::Stimulus> on;
    std::size_t j = i;
    for (; j < i + 2; ++j)
      for (uint32_t m = 0; m < 4; ++m)
        if (out.frames[j].m[m] != 0) {
          EXPECT_DOUBLE_EQ(out.frames[j].m[m], 0.8);
          on.push_back({out.frames[j].site, m});
        }
    EXPECT_LE(on.size(), 1u);
    if (!on.empty() && !was_on) vibrated.push_back(on[0]);
    was_on = !on.empty();
    i = j;
  }
  EXPECT_EQ(vibrated, (std::vector<ht::Stimulus>{expected[0], expected[1], expected[1], expected[2]}));
  EXPECT_EQ(out.frames.back().m, ht::Motors{});
}

TEST(HapticsDiscrimination, EndOfInputEndsTheSessionWithTheTrialsSoFar) {
  RecordingOutput out(kTwoArmbands);
  ht::DiscriminationOptions o;
  o.trials = 5;
  o.on_s = 0.2;
  std::istringstream in("f1\n");
  std::ostringstream said;
  const auto r = ht::run_discrimination(out, in, said, o);
  EXPECT_EQ(r.trials.size(), 1u);
}

TEST(HapticsDiscrimination, CsvFiles) {
  const std::vector<ht::TrialRecord> trials = {{1, {0, 1}, {0, 1}, 1.25}, {2, {1, 3}, {0, 3}, 0.5}};
  const auto r = ht::score(kTwoArmbands, trials);
  const fs::path dir = fs::temp_directory_path() / ("haptel_disc_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ht::write_trials_csv((dir / "t.csv").string(), r);
  ht::write_confusion_csv((dir / "c.csv").string(), r);
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  EXPECT_EQ(slurp(dir / "t.csv"),
            "trial,presented_site,presented_motor,answered_site,answered_motor,correct,response_s\n"
            "1,forearm,2,forearm,2,1,1.250\n"
            "2,upper_arm,4,forearm,4,0,0.500\n");
  EXPECT_EQ(
      slurp(dir / "c.csv"),
      "presented\\answered,forearm:1,forearm:2,forearm:3,forearm:4,upper_arm:1,upper_arm:2,upper_arm:3,upper_arm:4\n"
      "forearm:1,0,0,0,0,0,0,0,0\n"
      "forearm:2,0,1,0,0,0,0,0,0\n"
      "forearm:3,0,0,0,0,0,0,0,0\n"
      "forearm:4,0,0,0,0,0,0,0,0\n"
      "upper_arm:1,0,0,0,0,0,0,0,0\n"
      "upper_arm:2,0,0,0,0,0,0,0,0\n"
      "upper_arm:3,0,0,0,0,0,0,0,0\n"
      "upper_arm:4,0,0,0,1,0,0,0,0\n");
  fs::remove_all(dir);
}

// The real path: a trial config naming virtual_armband, loaded through the plug-in registry; the
// wiring pattern must appear in its haptics.csv in order, each motor alone, then all, then off.
TEST(HapticsRig, WiringTestThroughTheRealPluginLoading) {
  const fs::path dir = fs::temp_directory_path() / ("haptel_rig_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "trial.yaml";
  std::ofstream(cfg) << "backend: {plugin: fake}\n"
                        "input: {plugin: recorded_poses}\n"
                        "haptics:\n"
                        "  - {plugin: virtual_armband, period_s: 0.05, display: off}\n";
  {
    std::ostringstream log;
    auto rig = ht::PluginRig::open({cfg.string(), {}, (dir / "out").string()}, log);
    ASSERT_EQ(rig->sites().size(), 2u);
    EXPECT_EQ(rig->sites()[0].period_ns, 50'000'000);
    std::ostringstream said;
    ht::play(*rig, ht::wiring_test_pattern(rig->sites(), {1.0, 0.06, 0.02}), said);
    EXPECT_NE(said.str().find("upper_arm motor 4 of 4"), std::string::npos);
  }  // the rig zeroes and stops the device: haptics.csv is complete
  std::ifstream csv(dir / "out" / "haptics.csv");
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line, "t,site,m1,m2,m3,m4");
  // Collapse the rows into the sequence of distinct (site, motors) states while something vibrates.
  std::vector<std::string> pulses;
  std::string last;
  while (std::getline(csv, line)) {
    const auto c = line.find(',');
    const std::string state = line.substr(c + 1);
    if (state.find("255") == std::string::npos) {
      last.clear();
      continue;
    }
    if (state != last) pulses.push_back(state);
    last = state;
  }
  const std::vector<std::string> expected = {
      "forearm,255,0,0,0",       "forearm,0,255,0,0",        "forearm,0,0,255,0",   "forearm,0,0,0,255",
      "upper_arm,255,0,0,0",     "upper_arm,0,255,0,0",      "upper_arm,0,0,255,0", "upper_arm,0,0,0,255",
      "forearm,255,255,255,255", "upper_arm,255,255,255,255"};
  // The "all" step alternates forearm/upper_arm rows; keep the first occurrence of each.
  std::vector<std::string> distinct;
  for (const auto& p : pulses)
    if (std::find(distinct.begin(), distinct.end(), p) == distinct.end()) distinct.push_back(p);
  EXPECT_EQ(distinct, expected);
  fs::remove_all(dir);
}

TEST(HapticsRig, ConfigWithoutHapticsIsRefusedNamingTheSection) {
  const fs::path cfg = fs::temp_directory_path() / ("haptel_rig_none_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(cfg) << "backend: {plugin: fake}\ninput: {plugin: recorded_poses}\n";
  std::ostringstream log;
  try {
    ht::PluginRig::open({cfg.string(), {}, ""}, log);
    ADD_FAILURE() << "expected a config error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("haptics: no haptic device configured"), std::string::npos) << e.what();
  }
  fs::remove(cfg);
}

}  // namespace
