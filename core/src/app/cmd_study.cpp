// `haptel study run | merge | report`: the paper's experiment with synthetic operators (core/src/study).
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "loop/runtime.hpp"
#include "study/study_runner.hpp"
#include "study/study_stats.hpp"
#include "study/trial_table.hpp"

namespace haptel::app {

namespace {

struct StudyArgs {
  std::string study_file, out_dir, shard = "1/1";
  int subjects = 0, repetitions = 0, jobs = 1;
  std::vector<std::string> sets, trial_sets, merge_dirs;
  std::string report_dir;
};

void parse_shard(const std::string& text, int& k, int& n) {
  if (std::sscanf(text.c_str(), "%d/%d", &k, &n) != 2 || n < 1 || k < 1 || k > n)
    throw Exit(2, "--shard: expected K/N with 1 <= K <= N, got '" + text + "'");
}

void run(const StudyArgs& a) {
  study::StudySpec spec;
  try {
    spec = study::load_study(a.study_file, loop::asset_dir());
    std::vector<std::string> sets = a.sets;
    if (a.subjects > 0) sets.push_back("subjects=" + std::to_string(a.subjects));
    if (a.repetitions > 0) sets.push_back("repetitions=" + std::to_string(a.repetitions));
    study::override_study(spec, sets);
  } catch (const study::StudyError& e) {
    throw Exit(2, e.what());
  }
  study::RunStudyOptions o;
  o.out_dir = a.out_dir;
  o.jobs = a.jobs;
  o.trial_sets = a.trial_sets;
  o.progress = isatty(STDERR_FILENO) != 0;
  parse_shard(a.shard, o.shard_k, o.shard_n);
  try {
    const int faults = study::run_study(spec, o, std::cout);
    if (faults > 0) std::cout << faults << " trial(s) ended in a fault: see their run.log\n";
  } catch (const study::StudyError& e) {
    throw Exit(3, e.what());
  }
}

void add_study(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* study = app.add_subcommand("study", "The paper's experiment with synthetic operators: run, merge, report");
  study->require_subcommand(1);

  CLI::App* r = study->add_subcommand(
      "run", "Run every trial of STUDY.yaml (each an ordinary `haptel run`), then the statistics and figures");
  r->add_option("study", args->study_file, "the study, e.g. assets/studies/paper.yaml")->required();
  r->add_option("--out", args->out_dir, "the study folder (trials/, trials.csv, stats.*, fig9.*, fig10.*)")->required();
  r->add_option("--subjects", args->subjects, "override the number of subjects");
  r->add_option("--repetitions", args->repetitions, "override the repetitions per condition");
  r->add_option("--jobs", args->jobs, "trials run at once")->check(CLI::Range(1, 64));
  r->add_option("--shard", args->shard,
                "run every N-th trial, from the K-th (K/N); `haptel study merge` joins the shards");
  r->add_option("--set", args->sets, "study key=value (subjects, repetitions, seed, duration_s)");
  r->add_option("--trial-set", args->trial_sets, "key.path=value for every trial's `haptel run --set`");
  r->callback([args] { run(*args); });

  CLI::App* m =
      study->add_subcommand("merge", "Join shard folders into one study folder, with its statistics and figures");
  m->add_option("dirs", args->merge_dirs, "shard folders")->required();
  m->add_option("--out", args->out_dir, "the merged study folder")->required();
  m->callback([args] {
    try {
      study::merge_studies(args->merge_dirs, args->out_dir, std::cout);
    } catch (const std::exception& e) {
      throw Exit(2, e.what());
    }
  });

  CLI::App* rep = study->add_subcommand("report", "Print the statistics of a study folder (from its trials.csv)");
  rep->add_option("dir", args->report_dir, "the study folder")->required();
  rep->callback([args] {
    try {
      const auto trials = study::read_trials_csv((std::filesystem::path(args->report_dir) / "trials.csv").string());
      std::cout << study::render_markdown(study::analyse_study(trials));
    } catch (const std::exception& e) {
      throw Exit(2, e.what());
    }
  });
}

}  // namespace

HAPTEL_CLI_COMMAND("study", add_study);

}  // namespace haptel::app
