#include "study/study_stats.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

namespace haptel::study {
namespace {

using json = nlohmann::json;
using Value = std::optional<double>;

// What one trial contributes to a metric; nullopt when the trial does not count for it.
struct MetricDef {
  const char* name;
  const char* title;
  const char* unit;
  bool arcsine;
  Value (*value)(const TrialRecord&);
  const char* no_value;  // why a subject's trials in a condition can all lack a value
};

Value success_value(const TrialRecord& r) { return r.success ? 1.0 : 0.0; }
Value tau_value(const TrialRecord& r) { return r.max_tau_k_norm; }
Value fw_value(const TrialRecord& r) { return r.max_f_w_norm; }
Value time_value(const TrialRecord& r) {
  return r.success && r.completion_time_s >= 0 ? Value(r.completion_time_s) : std::nullopt;
}
Value true_tau_value(const TrialRecord& r) {
  return r.true_max_tau_k_norm >= 0 ? Value(r.true_max_tau_k_norm) : std::nullopt;
}
Value true_fw_value(const TrialRecord& r) {
  return r.true_max_f_w_norm >= 0 ? Value(r.true_max_f_w_norm) : std::nullopt;
}

constexpr MetricDef kMetrics[] = {
    {"success", "success rate", "", true, success_value, "no trial"},
    {"max_tau_k_norm", "max ‖τ_k‖ (estimated)", "N·m", false, tau_value, "no trial"},
    {"max_f_w_norm", "max ‖f_w‖ (estimated)", "N", false, fw_value, "no trial"},
    {"completion_time_s", "completion time (successful trials)", "s", false, time_value, "no successful trial"},
    {"true_max_tau_k_norm", "max ‖τ_k‖ (true contact forces)", "N·m", false, true_tau_value,
     "true force unknown in every trial"},
    {"true_max_f_w_norm", "max ‖f_w‖ (true contact forces)", "N", false, true_fw_value,
     "true force unknown in every trial"},
};
constexpr std::size_t kFirstTrueMetric = 4;

// kConditionLabels order: k = environment * 2 + feedback, with W/soft = 0 and N/hard = 1.
int condition_index(const TrialRecord& r) {
  const int fb = r.feedback == "W" ? 0 : r.feedback == "N" ? 1 : -1;
  const int env = r.environment == "soft" ? 0 : r.environment == "hard" ? 1 : -1;
  if (fb < 0 || env < 0)
    throw std::invalid_argument("trial of subject " + std::to_string(r.subject) + " (" + r.dir + "): feedback '" +
                                r.feedback + "' / environment '" + r.environment + "' is not W/N and soft/hard");
  return env * 2 + fb;
}

struct Acc {
  std::size_t trials = 0;  // any trial in the condition
  std::size_t values = 0;  // trials that count for the metric
  double sum = 0;
};
using SubjectAcc = std::array<Acc, 4>;

std::string join(const std::vector<std::string>& parts, const char* sep) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : sep) + p;
  return s;
}

// Empty when the subject has a value in every condition; else which are missing and why.
std::string missing_conditions(const SubjectAcc& cells, const MetricDef& def) {
  std::vector<std::string> none, no_value;
  for (std::size_t k = 0; k < 4; ++k) {
    if (cells[k].trials == 0)
      none.push_back(kConditionLabels[k]);
    else if (cells[k].values == 0)
      no_value.push_back(kConditionLabels[k]);
  }
  std::vector<std::string> reasons;
  if (!none.empty()) reasons.push_back("no trial in " + join(none, ", "));
  if (!no_value.empty()) reasons.push_back(std::string(def.no_value) + " in " + join(no_value, ", "));
  return join(reasons, "; ");
}

void fill_trials(MetricSummary& m, const std::vector<double>& values) {
  m.trials_n = values.size();
  m.trials_mean = mean(values);
  m.trials_sd = sample_sd(values);
}

void fill_cells(MetricSummary& m, const std::array<std::vector<double>, 4>& raw,
                const std::array<std::vector<double>, 4>& tested) {
  for (std::size_t k = 0; k < 4; ++k)
    m.cells[k] = {kConditionLabels[k], raw[k].size(), mean(raw[k]), sample_sd(raw[k]), shapiro_wilk(tested[k])};
}

MetricSummary summarise(const std::vector<TrialRecord>& records, const std::vector<int>& condition,
                        const MetricDef& def) {
  std::map<int, SubjectAcc> acc;
  std::vector<double> all;
  for (std::size_t i = 0; i < records.size(); ++i) {
    Acc& a = acc[records[i].subject][static_cast<std::size_t>(condition[i])];
    ++a.trials;
    if (const Value v = def.value(records[i])) {
      ++a.values;
      a.sum += *v;
      all.push_back(*v);
    }
  }
  MetricSummary m;
  m.name = def.name;
  m.title = def.title;
  m.unit = def.unit;
  m.arcsine = def.arcsine;
  fill_trials(m, all);
  std::array<std::vector<double>, 4> raw, tested;
  RmData y;
  for (const auto& [subject, cells] : acc) {
    if (std::string why = missing_conditions(cells, def); !why.empty()) {
      m.excluded.push_back({subject, why});
      continue;
    }
    m.subjects.push_back(subject);
    auto& row = y.emplace_back(2, std::vector<double>(2));
    for (std::size_t k = 0; k < 4; ++k) {
      const double v = cells[k].sum / static_cast<double>(cells[k].values);
      const double t = def.arcsine ? arcsine_sqrt(v) : v;
      raw[k].push_back(v);
      tested[k].push_back(t);
      row[k % 2][k / 2] = t;
      m.n_trials += cells[k].values;
    }
  }
  fill_cells(m, raw, tested);
  if (y.size() >= 2)
    m.anova = rm_anova_2way(y);
  else
    m.anova_note = "fewer than 2 subjects with a value in all four conditions";
  return m;
}

void fill_success_change(StudyStats& s) {
  const MetricSummary* m = find_metric(s, "success");
  s.success_rate_W = (m->cells[0].mean + m->cells[2].mean) / 2;
  s.success_rate_N = (m->cells[1].mean + m->cells[3].mean) / 2;
  if (std::isfinite(s.success_rate_W) && std::isfinite(s.success_rate_N) && s.success_rate_N > 0)
    s.success_change_percent = (s.success_rate_W - s.success_rate_N) / s.success_rate_N * 100.0;
}

}  // namespace

StudyStats analyse_study(const std::vector<TrialRecord>& records) {
  std::vector<int> condition;
  std::map<int, int> subjects;
  bool any_true = false;
  for (const auto& r : records) {
    condition.push_back(condition_index(r));
    subjects[r.subject] = 1;
    any_true = any_true || r.true_max_tau_k_norm >= 0 || r.true_max_f_w_norm >= 0;
  }
  StudyStats s;
  s.n_trials = records.size();
  s.n_subjects = subjects.size();
  const std::size_t n_metrics = any_true ? std::size(kMetrics) : kFirstTrueMetric;
  for (std::size_t i = 0; i < n_metrics; ++i) s.metrics.push_back(summarise(records, condition, kMetrics[i]));
  fill_success_change(s);
  return s;
}

const MetricSummary* find_metric(const StudyStats& stats, const std::string& name) {
  for (const auto& m : stats.metrics)
    if (m.name == name) return &m;
  return nullptr;
}

// ---- the paper's reported values (Sec. IV, 12 subjects) ---------------------------------------------
namespace {

constexpr double kPaperDf1 = 1, kPaperDf2 = 11;
constexpr double kPaperChangePercent = 111;
constexpr double kPaperTimeMean = 105.42, kPaperTimeSd = 59.70;

// One effect as printed: F < 0 when the paper gives none (it only says "not significant").
struct PaperEffect {
  double F;
  const char* p;
};
struct PaperMetric {
  const char* name;
  std::array<PaperEffect, 3> effects;  // feedback, environment, interaction
};
constexpr PaperEffect kNs = {-1, "n.s."};
constexpr PaperMetric kPaper[] = {
    {"success", {{{2.795, "0.001"}, {5.713, "0.036"}, kNs}}},
    {"max_tau_k_norm", {{{5.474, "0.039"}, {11.788, "0.006"}, kNs}}},
    {"max_f_w_norm", {{{25.933, "< 0.001"}, kNs, kNs}}},
    {"completion_time_s", {{kNs, kNs, kNs}}},
};
constexpr std::array<const char*, 3> kEffectNames = {"feedback", "environment", "interaction"};
constexpr std::array<const char*, 3> kEffectTitles = {"feedback (W vs N)", "environment (soft vs hard)",
                                                      "feedback × environment"};

const PaperMetric* paper_metric(const std::string& name) {
  for (const auto& p : kPaper)
    if (name == p.name) return &p;
  return nullptr;
}

// Whether the printed p is what the printed F gives on (1, 11), to the printed p's rounding.
bool paper_p_consistent(const PaperEffect& e) {
  const double from_f = f_survival(e.F, kPaperDf1, kPaperDf2);
  const std::string p = e.p;
  if (p.rfind("< ", 0) == 0) return from_f < std::stod(p.substr(2));
  return std::abs(from_f - std::stod(p)) <= 0.0005 + 1e-12;
}

const AnovaEffect& effect(const RmAnova2& a, std::size_t k) { return k == 0 ? a.a : k == 1 ? a.b : a.ab; }

// ---- stats.json ---------------------------------------------------------------------------------------

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json effect_json(const AnovaEffect& e) {
  return {{"ss", num(e.ss)},
          {"ss_error", num(e.ss_error)},
          {"df1", e.df1},
          {"df2", e.df2},
          {"F", num(e.F)},
          {"p", num(e.p)},
          {"partial_eta2", num(e.partial_eta2)},
          {"F_infinite", std::isinf(e.F)},
          {"note", e.note}};
}

json cell_json(const CellSummary& c) {
  return {{"n_subjects", c.n_subjects},
          {"mean", num(c.mean)},
          {"sd", num(c.sd)},
          {"shapiro_wilk", {{"W", num(c.normality.W)}, {"p", num(c.normality.p)}, {"note", c.normality.reason}}}};
}

json paper_json(const std::string& name) {
  const PaperMetric* p = paper_metric(name);
  if (!p) return nullptr;
  json j = json::object();
  for (std::size_t k = 0; k < 3; ++k) {
    const PaperEffect& e = p->effects[k];
    json ej = {{"p_printed", e.p}, {"F", nullptr}};
    if (e.F >= 0)
      ej = {{"p_printed", e.p},
            {"F", e.F},
            {"df1", kPaperDf1},
            {"df2", kPaperDf2},
            {"p_from_F", f_survival(e.F, kPaperDf1, kPaperDf2)},
            {"consistent", paper_p_consistent(e)}};
    j[kEffectNames[k]] = ej;
  }
  if (name == "completion_time_s") j["over_trials"] = {{"mean", kPaperTimeMean}, {"sd", kPaperTimeSd}};
  return j;
}

json metric_json(const MetricSummary& m) {
  json j = {{"title", m.title},
            {"unit", m.unit},
            {"transform", m.arcsine ? "arcsine_sqrt" : "none"},
            {"n_trials", m.n_trials},
            {"n_subjects", m.subjects.size()},
            {"subjects", m.subjects}};
  json ex = json::array();
  for (const auto& e : m.excluded) ex.push_back({{"subject", e.subject}, {"reason", e.reason}});
  j["excluded"] = ex;
  for (const auto& c : m.cells) j["cells"][c.label] = cell_json(c);
  j["over_trials"] = {{"n", m.trials_n}, {"mean", num(m.trials_mean)}, {"sd", num(m.trials_sd)}};
  if (m.anova) {
    for (std::size_t k = 0; k < 3; ++k) j["anova"][kEffectNames[k]] = effect_json(effect(*m.anova, k));
  } else {
    j["anova"] = nullptr;
  }
  j["anova_note"] = m.anova_note;
  j["paper"] = paper_json(m.name);
  return j;
}

}  // namespace

std::string stats_json(const StudyStats& stats) {
  json j = {
      {"n_trials", stats.n_trials},
      {"n_subjects", stats.n_subjects},
      {"factors", {{"A", "feedback: W, N"}, {"B", "environment: soft, hard"}}},
      {"success_rate_W", num(stats.success_rate_W)},
      {"success_rate_N", num(stats.success_rate_N)},
      {"success_change_percent", stats.success_change_percent ? json(*stats.success_change_percent) : json(nullptr)},
      {"paper", {{"success_change_percent", kPaperChangePercent}, {"n_subjects", 12}}}};
  j["metrics"] = json::object();
  for (const auto& m : stats.metrics) j["metrics"][m.name] = metric_json(m);
  return j.dump(2) + "\n";
}

// ---- stats.md -----------------------------------------------------------------------------------------
namespace {

std::string fmt(double v, int decimals) {
  if (std::isnan(v)) return "—";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string fmt_p(double p) {
  if (std::isnan(p)) return "—";
  if (p < 0.0001) return "< 0.0001";
  return fmt(p, 4);
}

std::string fmt_df(double df) { return fmt(df, std::floor(df) == df ? 0 : 2); }

int value_decimals(const MetricSummary& m) { return m.arcsine ? 3 : 2; }

std::string cells_table(const MetricSummary& m) {
  std::string s = "| condition | n | mean ± SD | Shapiro–Wilk W | p | note |\n|---|---|---|---|---|---|\n";
  const int d = value_decimals(m);
  for (const auto& c : m.cells)
    s += "| " + c.label + " | " + std::to_string(c.n_subjects) + " | " +
         (std::isnan(c.mean) ? "—" : fmt(c.mean, d) + " ± " + fmt(c.sd, d)) + " | " + fmt(c.normality.W, 3) + " | " +
         fmt_p(c.normality.p) + " | " + c.normality.reason + " |\n";
  return s;
}

std::string ours_cells(const AnovaEffect& e) {
  const std::string verdict = std::isnan(e.p) ? "—" : e.p < 0.05 ? "significant" : "n.s.";
  return "F(" + fmt_df(e.df1) + ", " + fmt_df(e.df2) + ") = " + fmt(e.F, 3) + " | " + fmt_p(e.p) + " | " +
         fmt(e.partial_eta2, 3) + " | " + verdict;
}

// The paper's columns and, when its printed F and p disagree, a note that says so.
std::string paper_cells(const PaperMetric* p, std::size_t k, std::string& note) {
  if (!p) return "— | — | —";
  const PaperEffect& e = p->effects[k];
  if (e.F < 0) return "— | " + std::string(e.p) + " | —";
  const double from_f = f_survival(e.F, kPaperDf1, kPaperDf2);
  if (!paper_p_consistent(e))
    note += (note.empty() ? "" : "; ") + std::string("the paper's F and p are inconsistent: F(1, 11) = ") +
            fmt(e.F, 3) + " gives p = " + fmt_p(from_f) + ", not " + e.p + " as printed";
  return "F(1, 11) = " + fmt(e.F, 3) + " | " + e.p + " | " + fmt_p(from_f);
}

std::string effects_table(const MetricSummary& m) {
  std::string s =
      "| effect | ours | p | partial η² | α = 0.05 | paper | paper p (printed) | p from the paper's F | note |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  const PaperMetric* p = paper_metric(m.name);
  for (std::size_t k = 0; k < 3; ++k) {
    const AnovaEffect& e = effect(*m.anova, k);
    std::string note = e.note;
    const std::string paper = paper_cells(p, k, note);
    s += "| " + std::string(kEffectTitles[k]) + " | " + ours_cells(e) + " | " + paper + " | " + note + " |\n";
  }
  return s;
}

std::string normality_line(const MetricSummary& m) {
  std::vector<std::string> low, untested;
  for (const auto& c : m.cells) {
    if (!c.normality.ok())
      untested.push_back(c.label);
    else if (c.normality.p < 0.05)
      low.push_back(c.label);
  }
  std::string s;
  if (untested.size() == m.cells.size())
    s = "no condition could be tested";
  else if (low.empty())
    s = untested.empty() ? "p ≥ 0.05 in every condition" : "p ≥ 0.05 in every tested condition";
  else
    s = "p < 0.05 in " + join(low, ", ");
  if (!untested.empty() && untested.size() < m.cells.size()) s += "; not tested in " + join(untested, ", ");
  return "Shapiro–Wilk: " + s + " (the paper: all data passed).\n";
}

std::string metric_header(const MetricSummary& m) {
  std::string s = "## " + m.title + (m.unit.empty() ? "" : " [" + m.unit + "]") + "\n\n";
  s += std::to_string(m.subjects.size()) + " subjects, " + std::to_string(m.n_trials) + " trials in the ANOVA.";
  if (m.arcsine)
    s += " Rates per subject and condition; the ANOVA and Shapiro–Wilk ran on asin(√rate), the table shows the "
         "rates.";
  s += "\n\n";
  for (const auto& e : m.excluded) s += "- excluded: subject " + std::to_string(e.subject) + " (" + e.reason + ")\n";
  if (!m.excluded.empty()) s += "\n";
  return s;
}

std::string metric_section(const MetricSummary& m) {
  std::string s = metric_header(m) + cells_table(m) + "\n" + normality_line(m) + "\n";
  if (m.anova)
    s += effects_table(m) + "\n";
  else
    s += "No ANOVA: " + m.anova_note + ".\n\n";
  if (!paper_metric(m.name)) s += "The paper reports only the estimated metric.\n\n";
  if (m.name == "completion_time_s")
    s += "Over the trials themselves: " + fmt(m.trials_mean, 2) + " ± " + fmt(m.trials_sd, 2) +
         " s (n = " + std::to_string(m.trials_n) + "); the paper: " + fmt(kPaperTimeMean, 2) + " ± " +
         fmt(kPaperTimeSd, 2) + " s (mean ± SD), no significant effect.\n\n";
  return s;
}

std::string summary_header(const StudyStats& stats) {
  std::string s = "# Simulated study: statistics\n\n";
  s += std::to_string(stats.n_trials) + " trials, " + std::to_string(stats.n_subjects) +
       " subjects. Per metric, each subject's trials in a condition are averaged first (the two targets "
       "pooled), then a two-way repeated-measures ANOVA with feedback (W: with haptic feedback, N: none) and "
       "environment (S: soft, H: hard) as within-subject factors, as in the paper (Sec. IV, 12 subjects: "
       "F(1, 11)). Conditions: " +
       join({"SW", "SN", "HW", "HN"}, ", ") + ".\n\n";
  s += "Success rate W " + fmt(stats.success_rate_W, 3) + ", N " + fmt(stats.success_rate_N, 3) + ": change W vs N " +
       (stats.success_change_percent
            ? (*stats.success_change_percent >= 0 ? "+" : "") + fmt(*stats.success_change_percent, 1) + " %"
            : std::string("undefined (N's rate is 0)")) +
       " (the paper: +" + fmt(kPaperChangePercent, 0) + " %).\n\n";
  return s;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

std::string render_markdown(const StudyStats& stats) {
  std::string s = summary_header(stats);
  for (const auto& m : stats.metrics) s += metric_section(m);
  return s;
}

void write_stats(const std::filesystem::path& folder, const StudyStats& stats) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error(folder.string() + ": cannot create the folder: " + ec.message());
  write_file(folder / "stats.json", stats_json(stats));
  write_file(folder / "stats.md", render_markdown(stats));
}

}  // namespace haptel::study
