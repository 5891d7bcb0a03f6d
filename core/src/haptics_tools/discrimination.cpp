#include "haptics_tools/discrimination.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <istream>
#include <ostream>
#include <random>
#include <stdexcept>

namespace haptel::haptics_tools {

namespace {

uint32_t motors_of(const SiteRef& s) { return std::min<uint32_t>(s.n_actuators, 4); }

// Unbiased integer in [0, n) from a 64-bit engine, by rejection (std::mt19937_64's output is specified
// by the standard; the distributions are not).
uint64_t below(std::mt19937_64& rng, uint64_t n) {
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do x = rng();
  while (x >= limit);
  return x % n;
}

std::string site_label(const SiteRef& s, uint32_t motor) { return s.name + ":" + std::to_string(motor + 1); }

}  // namespace

std::vector<Stimulus> draw_stimuli(const std::vector<SiteRef>& sites, int n, uint64_t seed) {
  if (sites.empty()) throw std::invalid_argument("no armband to stimulate");
  for (const auto& s : sites)
    if (motors_of(s) == 0) throw std::invalid_argument("armband '" + s.name + "' has no motor");
  std::mt19937_64 rng(seed);
  std::vector<Stimulus> out;
  for (int i = 0; i < n; ++i) {
    Stimulus st;
    st.site = static_cast<std::size_t>(below(rng, sites.size()));
    st.motor = static_cast<uint32_t>(below(rng, motors_of(sites[st.site])));
    out.push_back(st);
  }
  return out;
}

std::vector<char> site_letters(const std::vector<SiteRef>& sites) {
  std::vector<char> letters;
  for (const auto& s : sites) {
    const char c = s.name.empty() ? '?' : static_cast<char>(std::tolower(static_cast<unsigned char>(s.name[0])));
    if (std::find(letters.begin(), letters.end(), c) != letters.end())
      throw std::invalid_argument("two armbands start with the letter '" + std::string(1, c) +
                                  "': answers could not tell them apart");
    letters.push_back(c);
  }
  return letters;
}

ParsedAnswer parse_answer(std::string_view line, const std::vector<SiteRef>& sites) {
  ParsedAnswer r;
  std::string t;
  for (char c : line)
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '-' && c != ',')
      t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (t == "r") return {ParsedAnswer::Replay, {}, ""};
  if (t == "q") return {ParsedAnswer::Quit, {}, ""};
  const auto letters = site_letters(sites);
  std::optional<std::size_t> site;
  std::optional<uint32_t> motor;
  for (char c : t) {
    if (c >= '1' && c <= '9' && !motor) {
      motor = static_cast<uint32_t>(c - '1');
      continue;
    }
    const auto it = std::find(letters.begin(), letters.end(), c);
    if (it != letters.end() && !site) {
      site = static_cast<std::size_t>(it - letters.begin());
      continue;
    }
    r.problem = "could not read '" + std::string(line) + "'";
    return r;
  }
  if (!site && sites.size() == 1) site = 0;
  std::string layout;
  for (std::size_t i = 0; i < sites.size(); ++i)
    layout += std::string(i ? ", " : "") + letters[i] + " = " + sites[i].name;
  if (!site) {
    r.problem = "which armband? (" + layout + ")";
    return r;
  }
  if (!motor || *motor >= motors_of(sites[*site])) {
    r.problem = "which motor? (1 to " + std::to_string(motors_of(sites[*site])) + ")";
    return r;
  }
  return {ParsedAnswer::Answer, {*site, *motor}, ""};
}

std::size_t cell_index(const std::vector<SiteRef>& sites, const Stimulus& s) {
  std::size_t offset = 0;
  for (std::size_t i = 0; i < s.site; ++i) offset += motors_of(sites[i]);
  return offset + s.motor;
}

double DiscriminationResult::percent_correct() const {
  if (trials.empty()) return 0;
  const auto n = std::count_if(trials.begin(), trials.end(), [](const TrialRecord& t) { return t.correct(); });
  return 100.0 * static_cast<double>(n) / static_cast<double>(trials.size());
}

double DiscriminationResult::percent_armband_correct() const {
  if (trials.empty()) return 0;
  const auto n = std::count_if(trials.begin(), trials.end(),
                               [](const TrialRecord& t) { return t.presented.site == t.answered.site; });
  return 100.0 * static_cast<double>(n) / static_cast<double>(trials.size());
}

DiscriminationResult score(const std::vector<SiteRef>& sites, const std::vector<TrialRecord>& trials) {
  DiscriminationResult r;
  for (const auto& s : sites) r.site_names.push_back(s.name);
  for (const auto& s : sites)
    for (uint32_t m = 0; m < motors_of(s); ++m) r.labels.push_back(site_label(s, m));
  r.confusion.assign(r.labels.size(), std::vector<int>(r.labels.size(), 0));
  for (const auto& t : trials) ++r.confusion[cell_index(sites, t.presented)][cell_index(sites, t.answered)];
  r.trials = trials;
  return r;
}

DiscriminationResult run_discrimination(HapticOutput& rig, std::istream& in, std::ostream& out,
                                        const DiscriminationOptions& o) {
  if (o.trials <= 0) throw std::invalid_argument("--trials: expected a positive number of trials");
  if (!(o.intensity > 0 && o.intensity <= 1)) throw std::invalid_argument("--intensity: expected a value in (0, 1]");
  if (!(o.on_s > 0)) throw std::invalid_argument("--on: expected a positive duration in s");
  const auto& sites = rig.sites();
  const auto letters = site_letters(sites);
  const auto stimuli = draw_stimuli(sites, o.trials, o.seed);

  out << "Answer with the armband letter and the motor number, e.g. ";
  for (std::size_t i = 0; i < sites.size(); ++i)
    out << (i ? ", " : "") << letters[i] << "3 = " << sites[i].name << " motor 3";
  out << "; r replays, q ends.\n" << std::flush;

  std::vector<TrialRecord> done;
  const std::vector<Motors> off(sites.size(), Motors{});
  for (int i = 0; i < o.trials; ++i) {
    const Stimulus& st = stimuli[static_cast<std::size_t>(i)];
    std::vector<Motors> on = off;
    on[st.site][st.motor] = o.intensity;
    out << "trial " << (i + 1) << " of " << o.trials << ": feel...\n" << std::flush;
    bool answered = false, quit = false;
    while (!answered && !quit) {
      hold(rig, on, o.on_s);
      hold(rig, off, 0.0);  // one all-zero frame right away
      const int64_t asked_at = rig.now_ns();
      for (;;) {
        out << "which armband and motor? " << std::flush;
        std::string line;
        if (!std::getline(in, line) || cancel_requested().load()) {
          quit = true;
          break;
        }
        const ParsedAnswer a = parse_answer(line, sites);
        if (a.kind == ParsedAnswer::Quit) {
          quit = true;
          break;
        }
        if (a.kind == ParsedAnswer::Replay) break;  // vibrate again, same stimulus
        if (a.kind == ParsedAnswer::Invalid) {
          out << "  " << a.problem << "\n";
          continue;
        }
        done.push_back({i + 1, st, a.answer, static_cast<double>(rig.now_ns() - asked_at) * 1e-9});
        answered = true;
        break;
      }
    }
    if (quit) break;
  }
  return score(sites, done);
}

void write_trials_csv(const std::string& path, const DiscriminationResult& r) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot create the file");
  f << "trial,presented_site,presented_motor,answered_site,answered_motor,correct,response_s\n";
  for (const auto& t : r.trials) {
    char resp[32];
    std::snprintf(resp, sizeof resp, "%.3f", t.response_s);
    f << t.trial << ',' << r.site_names.at(t.presented.site) << ',' << t.presented.motor + 1 << ','
      << r.site_names.at(t.answered.site) << ',' << t.answered.motor + 1 << ',' << (t.correct() ? 1 : 0) << ',' << resp
      << '\n';
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

void write_confusion_csv(const std::string& path, const DiscriminationResult& r) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot create the file");
  f << "presented\\answered";
  for (const auto& l : r.labels) f << ',' << l;
  f << '\n';
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    f << r.labels[i];
    for (int c : r.confusion[i]) f << ',' << c;
    f << '\n';
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

void print_report(std::ostream& out, const DiscriminationResult& r) {
  char line[160];
  std::snprintf(line, sizeof line, "%zu trial(s): %.1f %% correct (armband and motor), %.1f %% right armband\n",
                r.trials.size(), r.percent_correct(), r.percent_armband_correct());
  out << line << "confusion matrix (rows: presented, columns: answered):\n";
  std::size_t w = 11;
  for (const auto& l : r.labels) w = std::max(w, l.size() + 1);
  out << std::setw(static_cast<int>(w)) << "";
  for (const auto& l : r.labels) out << std::setw(static_cast<int>(w)) << l;
  out << '\n';
  for (std::size_t i = 0; i < r.labels.size(); ++i) {
    out << std::setw(static_cast<int>(w)) << r.labels[i];
    for (int c : r.confusion[i]) out << std::setw(static_cast<int>(w)) << c;
    out << '\n';
  }
}

}  // namespace haptel::haptics_tools
