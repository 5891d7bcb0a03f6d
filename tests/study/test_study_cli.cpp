// A small study through the real executable: every trial an ordinary `haptel run` with its own folder;
// trials.csv, the statistics and the figures written; four shards merged give exactly the single run's
// trials.csv and stats.json; `haptel study report` prints the table.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "file_text.hpp"
#include "run_command.hpp"
#include "study/trial_table.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kStudy = std::string(HAPTEL_SOURCE_DIR) + "/assets/studies/paper.yaml";
// One subject, one repetition: the eight conditions, 10 s each.
const std::string kSmall = " --subjects 1 --repetitions 1 --set duration_s=10";
}  // namespace

TEST(StudyCli, ASmallStudyRunsWholeAndInFourShardsThatMergeToTheSame) {
  const fs::path root = fs::temp_directory_path() / ("haptel_study_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string exe = HAPTEL_EXE;
  const auto whole = haptel_test::run_command(exe + " study run " + kStudy + kSmall + " --jobs 2 --out " +
                                              (root / "whole").string() + " 2>&1");
  ASSERT_EQ(whole.code, 0) << whole.out;
  EXPECT_NE(whole.out.find("8 trials in"), std::string::npos) << whole.out;
  EXPECT_NE(whole.out.find("logical cores"), std::string::npos) << "the machine is noted: " << whole.out;
  for (const char* f :
       {"trials.csv", "stats.json", "stats.md", "fig9.svg", "fig9.png", "fig10.svg", "fig10.png", "study.json"})
    EXPECT_TRUE(fs::exists(root / "whole" / f)) << f;
  const auto trials = haptel::study::read_trials_csv((root / "whole" / "trials.csv").string());
  ASSERT_EQ(trials.size(), 8u);
  for (const auto& t : trials) {
    EXPECT_TRUE(fs::exists(root / "whole" / t.dir / "summary.json")) << t.dir;
    EXPECT_TRUE(fs::exists(root / "whole" / t.dir / "log.csv")) << t.dir;
    EXPECT_TRUE(fs::exists(root / "whole" / t.dir / "operator.csv")) << t.dir;
    EXPECT_NE(t.outcome, "fault") << t.dir << ": " << t.stop_cause;
  }
  std::string shards;
  for (int k = 1; k <= 4; ++k) {
    const auto shard =
        haptel_test::run_command(exe + " study run " + kStudy + kSmall + " --shard " + std::to_string(k) + "/4 --out " +
                                 (root / ("s" + std::to_string(k))).string() + " 2>&1");
    ASSERT_EQ(shard.code, 0) << shard.out;
    shards += " " + (root / ("s" + std::to_string(k))).string();
  }
  const auto merged =
      haptel_test::run_command(exe + " study merge" + shards + " --out " + (root / "merged").string() + " 2>&1");
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_EQ(haptel_test::file_text(root / "merged" / "trials.csv"),
            haptel_test::file_text(root / "whole" / "trials.csv"));
  EXPECT_EQ(haptel_test::file_text(root / "merged" / "stats.json"),
            haptel_test::file_text(root / "whole" / "stats.json"));
  const auto report = haptel_test::run_command(exe + " study report " + (root / "merged").string() + " 2>&1");
  ASSERT_EQ(report.code, 0) << report.out;
  EXPECT_NE(report.out.find("SW"), std::string::npos) << report.out;
  // A shard alone cannot be merged as the whole study.
  const auto partial = haptel_test::run_command(exe + " study merge " + (root / "s1").string() + " --out " +
                                                (root / "partial").string() + " 2>&1");
  EXPECT_EQ(partial.code, 2) << partial.out;
  fs::remove_all(root);
}
