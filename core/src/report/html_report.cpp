#include "report/html_report.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "log/log_reader.hpp"
#include "log/summary.hpp"
#include "report/trial_timeline.hpp"
#include "study/fig10_trials.hpp"
#include "study/figures.hpp"
#include "view/base64.hpp"

namespace haptel::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw ReportError(p.string() + ": cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// PLplot's SVG as an element of the page: without its XML prolog, scaled to the page's width.
std::string inline_svg(const fs::path& p) {
  std::string svg = file_text(p);
  const std::size_t start = svg.find("<svg");
  if (start == std::string::npos) throw ReportError(p.string() + ": not an SVG file");
  return "<div class=\"figure\">" + svg.substr(start) + "</div>\n";
}

std::string number(const json& j, const char* key, const char* format) {
  if (!j.contains(key) || !j[key].is_number()) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, j[key].get<double>());
  return buf;
}

void row(std::ostringstream& html, const std::string& name, const std::string& value) {
  html << "<tr><th>" << escaped(name) << "</th><td>" << value << "</td></tr>\n";
}

std::string summary_table(const json& s) {
  std::ostringstream html;
  html << "<table>\n";
  const std::string detail = s.value("outcome_detail", "");
  row(html, "outcome",
      "<b>" + escaped(s.value("outcome", "?")) + "</b>" + (detail.empty() ? "" : " (" + escaped(detail) + ")"));
  row(html, "completion time", number(s, "completion_time_s", "%.2f s"));
  row(html, "config", escaped(s.value("config_file", "?")));
  for (const auto& p : s.value("plugins", json::array()))
    row(html, p.value("role", "?"), escaped(p.value("name", "?") + " " + p.value("version", "")));
  row(html, "mode, seed", escaped(s.value("mode", "?")) + ", " + std::to_string(s.value("seed", 0ULL)));
  row(html, "duration",
      number(s, "duration_s", "%.3f s") + " in " + number(s, "wall_s", "%.2f s") + " wall, " +
          std::to_string(s.value("cycles", 0ULL)) + " cycles, " + std::to_string(s.value("deadline_misses", 0ULL)) +
          " deadline misses");
  row(html, "max |τ_k| estimated / true",
      number(s, "max_tau_k_norm", "%.2f N·m") + " / " + number(s, "true_max_tau_k_norm", "%.2f N·m"));
  row(html, "max |f_w| estimated / true",
      number(s, "max_f_w_norm", "%.2f N") + " / " + number(s, "true_max_f_w_norm", "%.2f N"));
  if (s.contains("haptic_frames") && s["haptic_frames"].is_object())
    for (const auto& [site, n] : s["haptic_frames"].items())
      row(html, "armband frames: " + site, n.is_number() ? std::to_string(n.get<long long>()) : "?");
  for (const auto& e : s.value("safety_events", json::array())) {
    char t[32];
    std::snprintf(t, sizeof t, "%.3f s", e.value("t", 0.0));
    row(html, std::string("safety event at ") + t, escaped(e.value("detail", "")));
  }
  html << "</table>\n";
  return html.str();
}

json read_summary(const fs::path& path) {
  try {
    return json::parse(log::read_summary_text(path.string()));
  } catch (const json::exception& e) {
    throw ReportError(path.string() + ": not valid JSON: " + e.what());
  } catch (const std::runtime_error& e) {
    throw ReportError(e.what());
  }
}

// The path figure of this trial: the end effector's path, its contacts and the scene's objects.
void write_paths(const fs::path& dir, bool png) {
  const study::Fig10Trial trial = study::fig10_trial_from_log((dir / "log.csv").string(), "");
  std::vector<study::FigObstacle> obstacles;
  try {
    const std::string scene = study::scene_of_trial(dir);
    if (!scene.empty()) obstacles = study::obstacles_of_scene(scene);
  } catch (const std::exception&) {
    // The path and the contacts still tell the story without the outlines.
  }
  study::write_path_figure({{&trial, &obstacles, ""}}, dir.string(), "paths", png);
}

const char* kStyle =
    "body{font-family:sans-serif;margin:2em;max-width:1100px}"
    "table{border-collapse:collapse}th,td{text-align:left;padding:3px 12px;border-bottom:1px solid #ddd}"
    ".figure svg{width:100%;height:auto}img{max-width:100%}";

}  // namespace

std::string write_html_report(const std::string& dir_text, bool png) {
  const fs::path dir(dir_text);
  const json summary = read_summary(dir / "summary.json");
  log::LogTable log;
  try {
    log = log::read_log_csv((dir / "log.csv").string());
    write_trial_timeline(log, dir.string(), png);
    write_paths(dir, png);
  } catch (const log::LogReadError& e) {
    throw ReportError(e.what());
  } catch (const json::exception& e) {
    throw ReportError((dir / "summary.json").string() + ": " + e.what());
  }
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>haptel trial: "
       << escaped(dir.filename().string()) << "</title><style>" << kStyle << "</style></head><body>\n"
       << "<h1>haptel trial report</h1>\n<p>" << escaped(fs::absolute(dir).string()) << "</p>\n"
       << summary_table(summary)
       << (log.torn_tail() ? "<p>log.csv ends in a row cut short (the run was killed); that row is left out.</p>\n"
                           : "")
       << "<h2>Over time</h2>\n"
       << inline_svg(dir / "timeline.svg") << "<h2>The end effector's path</h2>\n"
       << inline_svg(dir / "paths.svg");
  if (fs::exists(dir / "camera.png"))
    html << "<h2>The wrist camera's last frame</h2>\n<img alt=\"wrist camera\" src=\"data:image/png;base64,"
         << view::base64(file_text(dir / "camera.png")) << "\">\n";
  html << "</body></html>\n";
  const fs::path out = dir / "report.html";
  std::ofstream file(out);
  if (!(file << html.str())) throw ReportError(out.string() + ": cannot write");
  return out.string();
}

}  // namespace haptel::report
