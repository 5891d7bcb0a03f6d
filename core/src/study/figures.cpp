// Fig. 9 and Fig. 10 through PLplot's C API (the files: plot/plot_file.hpp).
#include "study/figures.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include "plot/plot_file.hpp"

namespace haptel::study {
namespace {

using namespace plot;

// ---- Fig. 9 --------------------------------------------------------------------------------------------

constexpr std::array<const char*, 4> kConditions{"SW", "SN", "HW", "HN"};

int condition_index(const TrialRecord& r) {
  const std::string label = condition_label(r);
  for (std::size_t i = 0; i < kConditions.size(); ++i)
    if (label == kConditions[i]) return static_cast<int>(i);
  return -1;
}

// One bar: the subjects' own means (each over that subject's trials in the condition), and their
// mean and sample SD.
struct Cell {
  std::vector<double> subject_means;
  double mean = 0;
  double sd = 0;
};

using Metric = std::optional<double> (*)(const TrialRecord&);

std::array<Cell, 4> aggregate(const std::vector<TrialRecord>& trials, Metric metric) {
  std::array<std::map<int, std::pair<double, int>>, 4> sums;  // subject -> (sum, count)
  for (const TrialRecord& r : trials) {
    const int c = condition_index(r);
    const std::optional<double> v = metric(r);
    if (c < 0 || !v || !std::isfinite(*v)) continue;
    auto& [sum, n] = sums[c][r.subject];
    sum += *v;
    ++n;
  }
  std::array<Cell, 4> cells;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    Cell& cell = cells[c];
    for (const auto& [subject, s] : sums[c]) cell.subject_means.push_back(s.first / s.second);
    const auto n = static_cast<double>(cell.subject_means.size());
    if (n == 0) continue;
    for (double m : cell.subject_means) cell.mean += m / n;
    double ss = 0;
    for (double m : cell.subject_means) ss += (m - cell.mean) * (m - cell.mean);
    cell.sd = n > 1 ? std::sqrt(ss / (n - 1)) : 0;
  }
  return cells;
}

struct BarPanel {
  std::string title;
  std::string y_label;
  std::array<Cell, 4> cells;
  std::optional<double> y_max;  // fixed top of the axis (the success rate's 100 %)
};

double axis_top(const BarPanel& p) {
  if (p.y_max) return *p.y_max;
  double top = 0;
  for (const Cell& c : p.cells) {
    top = std::max(top, c.mean + c.sd);
    for (double m : c.subject_means) top = std::max(top, m);
  }
  return top > 0 ? 1.15 * top : 1.0;
}

void draw_bar(int c, const Cell& cell, double y_top) {
  if (cell.subject_means.empty()) {
    plcol0(kSlate);
    plptex(c, 0.05 * y_top, 1, 0, 0.5, "no data");
    return;
  }
  const double x0 = c - 0.35, x1 = c + 0.35;
  const std::vector<double> bx{x0, x1, x1, x0, x0}, by{0, 0, cell.mean, cell.mean, 0};
  plcol0(kSW + c);
  plfill(4, bx.data(), by.data());
  plcol0(kBlack);
  polyline(bx, by);
  // The subjects spread across the bar so that equal means do not hide each other.
  const auto n = cell.subject_means.size();
  std::vector<double> sx(n);
  for (std::size_t k = 0; k < n; ++k) sx[k] = c + (n > 1 ? 0.5 * (static_cast<double>(k) / (n - 1) - 0.5) : 0.0);
  plcol0(kSlate);
  text_size(0.5);
  plstring(static_cast<PLINT>(n), sx.data(), cell.subject_means.data(), "●");
  text_size(1.0);
  const double x = c, lo = cell.mean - cell.sd, hi = cell.mean + cell.sd;
  plcol0(kBlack);
  plwidth(1.5);
  if (cell.sd > 0) plerry(1, &x, &lo, &hi);
  plwidth(1.0);
}

void draw_bar_panel(const BarPanel& p, double vx0, double vx1, double vy0, double vy1) {
  const double y_top = axis_top(p);
  plvpor(vx0, vx1, vy0, vy1);
  plwind(-0.5, 3.5, 0, y_top);
  for (int c = 0; c < 4; ++c) draw_bar(c, p.cells[c], y_top);
  plcol0(kBlack);
  plbox("bc", 0, 0, "bcnstv", 0, 0);
  for (int c = 0; c < 4; ++c) {
    const double at = (c + 0.5) / 4;
    plmtex("b", 1.3, at, 0.5, kConditions[c]);
    text_size(0.75);
    const std::string n = "n = " + std::to_string(p.cells[c].subject_means.size());
    plmtex("b", 4.0, at, 0.5, n.c_str());
    text_size(1.0);
  }
  plmtex("l", 4.2, 0.5, 0.5, p.y_label.c_str());
  text_size(1.15);
  plmtex("t", 1.2, 0.5, 0.5, p.title.c_str());
  text_size(1.0);
}

std::optional<double> success_percent(const TrialRecord& r) { return r.success ? 100.0 : 0.0; }
std::optional<double> tau_k(const TrialRecord& r) { return r.max_tau_k_norm; }
std::optional<double> f_w(const TrialRecord& r) { return r.max_f_w_norm; }
std::optional<double> completion_time(const TrialRecord& r) {
  if (!r.success || r.completion_time_s < 0) return std::nullopt;
  return r.completion_time_s;
}

std::vector<BarPanel> fig9_panels(const std::vector<TrialRecord>& trials) {
  return {{"(a) Success rate", "success rate (%)", aggregate(trials, success_percent), 110.0},
          {"(b) Arm collision torque", "max‖τ#dk#u‖ (N·m)", aggregate(trials, tau_k), std::nullopt},
          {"(c) Hand/wrist collision force", "max‖f#dw#u‖ (N)", aggregate(trials, f_w), std::nullopt},
          {"(d) Completion time (successful trials)", "completion time (s)", aggregate(trials, completion_time),
           std::nullopt}};
}

void draw_caption(const char* text) {
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  plcol0(kBlack);
  text_size(0.85);
  plptex(0.5, 0.025, 1, 0, 0.5, text);
  text_size(1.0);
}

// ---- Fig. 10 -------------------------------------------------------------------------------------------

enum class View { top, side };  // top: x–y, side: x–z

struct Box2 {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  void add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
};

double vertical(const std::array<double, 3>& p, View v) { return v == View::top ? p[1] : p[2]; }

// A NaN from a broken log would otherwise reach PLplot, which draws it anywhere.
bool finite(const std::array<double, 3>& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}
bool drawable(const FigObstacle& o) { return finite(o.xyz) && finite(o.size) && std::isfinite(o.yaw); }

using Outline = std::vector<std::array<double, 2>>;  // closed: the last point repeats the first

Outline circle(double cx, double cy, double r) {
  Outline o;
  constexpr int kSegments = 64;
  for (int i = 0; i <= kSegments; ++i) {
    const double a = 2 * std::numbers::pi * i / kSegments;
    o.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return o;
}

Outline rectangle(double cx, double cy, double hx, double hy, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Outline o;
  for (auto [u, v] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}, {-hx, -hy}})
    o.push_back({cx + c * u - s * v, cy + s * u + c * v});
  return o;
}

// The top view shows the footprint turned by yaw; the side view the obstacle's extent along x and z.
Outline outline(const FigObstacle& o, View v) {
  const auto& [x, y, z] = o.xyz;
  const auto& sz = o.size;
  if (o.shape == "sphere") return circle(x, v == View::top ? y : z, sz[0]);
  if (o.shape == "cylinder") return v == View::top ? circle(x, y, sz[0]) : rectangle(x, z, sz[0], sz[1] / 2, 0);
  if (v == View::top) return rectangle(x, y, sz[0] / 2, sz[1] / 2, o.yaw);
  const double hx = std::abs(std::cos(o.yaw)) * sz[0] / 2 + std::abs(std::sin(o.yaw)) * sz[1] / 2;
  return rectangle(x, z, hx, sz[2] / 2, 0);
}

void check_shapes(const std::vector<FigObstacle>& obstacles, const std::string& file) {
  for (const FigObstacle& o : obstacles)
    if (o.shape != "box" && o.shape != "cylinder" && o.shape != "sphere")
      throw std::runtime_error(file + ": obstacle '" + o.name + "' has unknown shape '" + o.shape + "'");
}

Box2 extent(const Fig10Trial& t, const std::vector<FigObstacle>& obstacles, View v) {
  Box2 b;
  for (const auto& p : t.path_B)
    if (finite(p)) b.add(p[0], vertical(p, v));
  for (const auto& c : t.contacts)
    if (finite(c.p_B)) b.add(c.p_B[0], vertical(c.p_B, v));
  for (const auto& o : obstacles)
    if (drawable(o))
      for (const auto& q : outline(o, v)) b.add(q[0], q[1]);
  return b;
}

struct Frame {
  Box2 top, side;  // world ranges shared by every column, so their panels compare directly
};

Frame path_frame(const std::vector<PathColumn>& columns) {
  Frame f;
  for (View v : {View::top, View::side}) {
    Box2& b = v == View::top ? f.top : f.side;
    for (const PathColumn& c : columns)
      if (const Box2 e = extent(*c.trial, *c.obstacles, v); !e.empty()) b.add(e.x0, e.y0), b.add(e.x1, e.y1);
    if (b.empty()) b = Box2{-0.5, 0.5, -0.5, 0.5};
    // At least 0.2 m each way, so that a trial that hardly moved is not blown up to millimetres.
    const double pad = 0.06 * std::max(b.x1 - b.x0, b.y1 - b.y0);
    const double px = pad + std::max(0.0, 0.1 - (b.x1 - b.x0) / 2), py = pad + std::max(0.0, 0.1 - (b.y1 - b.y0) / 2);
    b = Box2{b.x0 - px, b.x1 + px, b.y0 - py, b.y1 + py};
  }
  f.side.x0 = f.top.x0 = std::min(f.top.x0, f.side.x0);  // one x axis for both views
  f.side.x1 = f.top.x1 = std::max(f.top.x1, f.side.x1);
  return f;
}

// Largest first, so that a table under everything does not hide what stands on it.
void draw_obstacles(const std::vector<FigObstacle>& obstacles, View v) {
  std::vector<std::pair<double, Outline>> shapes;
  for (const FigObstacle& o : obstacles) {
    Box2 b;
    Outline ol = drawable(o) ? outline(o, v) : Outline{};
    for (const auto& q : ol) b.add(q[0], q[1]);
    shapes.emplace_back(b.empty() ? 0.0 : (b.x1 - b.x0) * (b.y1 - b.y0), std::move(ol));
  }
  std::vector<std::size_t> order(obstacles.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return shapes[a].first > shapes[b].first; });
  for (std::size_t i : order) {
    if (shapes[i].second.empty()) continue;
    std::vector<double> x, y;
    for (const auto& q : shapes[i].second) x.push_back(q[0]), y.push_back(q[1]);
    plcol0(obstacles[i].soft ? kSoftFill : kHardFill);
    plfill(static_cast<PLINT>(x.size()) - 1, x.data(), y.data());
    plcol0(obstacles[i].soft ? kSoftLine : kHardLine);
    plwidth(1.5);
    polyline(x, y);
  }
  plwidth(1.0);
}

void draw_trial(const Fig10Trial& t, View v) {
  std::vector<double> x, y;
  for (const auto& p : t.path_B)
    if (finite(p)) x.push_back(p[0]), y.push_back(vertical(p, v));
  plcol0(kPath);
  plwidth(2.0);
  polyline(x, y);
  plwidth(1.0);
  if (!x.empty()) plstring(1, x.data(), y.data(), "○");
  for (int channel : {1, 2}) {
    std::vector<double> cx, cy;
    for (const FigContact& c : t.contacts)
      if (c.channel == channel && finite(c.p_B)) cx.push_back(c.p_B[0]), cy.push_back(vertical(c.p_B, v));
    plcol0(channel == 1 ? kHand : kArm);
    text_size(0.8);
    plstring(static_cast<PLINT>(cx.size()), cx.data(), cy.data(), channel == 1 ? "●" : "▲");
    text_size(1.0);
  }
}

// The path figure's page, in pixels: a column per trial with the top view above the side view (an
// engineering drawing: they share the x axis), every panel at the same metres-to-pixels scale, so that
// the page's height follows the scene's proportions.
struct Fig10Layout {
  static constexpr PLINT kColumnWidth = 700;  // px of page per column
  static constexpr double kColumn = 540;      // px across one panel, at most
  static constexpr double kLegend = 120;      // px for the legend along the bottom edge
  static constexpr double kBelow = 85;        // px under a panel: tick labels and the axis label
  static constexpr double kAbove = 50;        // px over a panel: its title
  PLINT width = 0;
  double scale = 0;  // px per metre
  PLINT height = 0;
};

Fig10Layout fig10_layout(const Frame& f, std::size_t columns) {
  Fig10Layout l;
  // One column gets room for its legend beside the panel's width.
  l.width = columns <= 1 ? 1000 : Fig10Layout::kColumnWidth * static_cast<PLINT>(columns);
  const double margins = Fig10Layout::kLegend + 2 * (Fig10Layout::kBelow + Fig10Layout::kAbove) + 20;
  const double tall = (f.top.y1 - f.top.y0) + (f.side.y1 - f.side.y0);
  l.scale = Fig10Layout::kColumn / (f.top.x1 - f.top.x0);
  // A scene much taller than wide would make an endless page: limit it and shrink the scale instead.
  const double max_height = 1.6 * 2 * Fig10Layout::kColumnWidth;
  l.scale = std::min(l.scale, (max_height - margins) / tall);
  l.height = static_cast<PLINT>(std::ceil(margins + tall * l.scale));
  return l;
}

void draw_view_panel(const Fig10Trial& t, const std::vector<FigObstacle>& obstacles, View v, const Box2& world,
                     double left_px, double bottom_px, const Fig10Layout& l, const std::string& title) {
  const double w = (world.x1 - world.x0) * l.scale, h = (world.y1 - world.y0) * l.scale;
  plvpor(left_px / l.width, (left_px + w) / l.width, bottom_px / l.height, (bottom_px + h) / l.height);
  plwind(world.x0, world.x1, world.y0, world.y1);
  draw_obstacles(obstacles, v);
  draw_trial(t, v);
  plcol0(kBlack);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  plmtex("b", 3.2, 0.5, 0.5, "x (m)");
  plmtex("l", 4.6, 0.5, 0.5, v == View::top ? "y (m)" : "z (m)");
  text_size(0.9);
  plmtex("t", 1.2, 0.5, 0.5, title.c_str());
  text_size(1.0);
}

// Drawn by hand rather than with pllegend(), which sizes its columns from PLplot's own estimate of
// the text's width and, with the cairo fonts, spreads them past the page's edges.
struct LegendEntry {
  enum Kind { line, symbol, box } kind;
  Colour colour;
  const char* symbol_or_text;
  const char* text;
};

void draw_legend_sample(const LegendEntry& e, double x, double y) {
  constexpr double w = 0.035, h = 0.12;  // world units of the legend strip: its width and height are 1
  plcol0(e.colour);
  if (e.kind == LegendEntry::line) {
    const std::vector<double> lx{x, x + w}, ly{y, y};
    plwidth(2.0);
    polyline(lx, ly);
    plwidth(1.0);
  } else if (e.kind == LegendEntry::symbol) {
    const double sx = x + w / 2;
    text_size(0.8);
    plstring(1, &sx, &y, e.symbol_or_text);
    text_size(1.0);
  } else {
    const std::vector<double> bx{x, x + w, x + w, x, x}, by{y - h, y - h, y + h, y + h, y - h};
    plfill(4, bx.data(), by.data());
    plcol0(e.colour == kSoftFill ? kSoftLine : kHardLine);
    polyline(bx, by);
  }
}

void draw_fig10_legend(const Fig10Layout& l) {
  plvpor(0, 1, 0, Fig10Layout::kLegend / l.height);
  plwind(0, 1, 0, 1);
  const std::array<LegendEntry, 6> entries{{
      {LegendEntry::line, kPath, "", "hand path"},
      {LegendEntry::symbol, kPath, "○", "start of the path"},
      {LegendEntry::symbol, kHand, "●", "hand contact (forearm armband)"},
      {LegendEntry::symbol, kArm, "▲", "arm contact (upper-arm armband)"},
      {LegendEntry::box, kSoftFill, "", "soft obstacle"},
      {LegendEntry::box, kHardFill, "", "hard obstacle"},
  }};
  // Three columns of two on a page of two or more trial columns; two of three on a page of one.
  const bool narrow = l.width < 2 * Fig10Layout::kColumnWidth;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double x = narrow ? std::array{0.05, 0.50}[i / 3] : std::array{0.07, 0.30, 0.72}[i / 2];
    const double y = narrow ? std::array{0.80, 0.50, 0.20}[i % 3] : (i % 2 == 0 ? 0.62 : 0.28);
    draw_legend_sample(entries[i], x, y);
    plcol0(kBlack);
    plptex(x + 0.045, y, 1, 0, 0, entries[i].text);
  }
}

}  // namespace

void write_fig9(const std::vector<TrialRecord>& trials, const std::string& dir) {
  const std::vector<BarPanel> panels = fig9_panels(trials);
  write_figure(dir, "fig9", 1400, 1050, [&] {
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const double x0 = 0.09 + 0.5 * static_cast<double>(i % 2), y0 = i < 2 ? 0.60 : 0.15;
      draw_bar_panel(panels[i], x0, x0 + 0.38, y0, y0 + 0.32);
    }
    draw_caption(
        "S/H: soft/hard obstacles; W/N: with/without haptic feedback. Bars: mean over subjects ± SD; "
        "dots: each subject's mean.");
  });
}

void write_fig10(const Fig10Trial& soft, const Fig10Trial& hard, const std::vector<FigObstacle>& obstacles_soft,
                 const std::vector<FigObstacle>& obstacles_hard, const std::string& dir) {
  write_path_figure({{&soft, &obstacles_soft, "(a) "}, {&hard, &obstacles_hard, "(b) "}}, dir, "fig10", true);
}

void write_path_figure(const std::vector<PathColumn>& columns, const std::string& dir, const std::string& stem,
                       bool png) {
  const std::string file = (std::filesystem::path(dir) / (stem + ".svg")).string();
  for (const PathColumn& c : columns) check_shapes(*c.obstacles, file);
  const Frame frame = path_frame(columns);
  const Fig10Layout l = fig10_layout(frame, columns.size());
  write_figure(
      dir, stem, l.width, l.height,
      [&] {
        const double side_bottom = Fig10Layout::kLegend + Fig10Layout::kBelow;
        const double top_bottom =
            side_bottom + (frame.side.y1 - frame.side.y0) * l.scale + Fig10Layout::kAbove + Fig10Layout::kBelow;
        for (std::size_t col = 0; col < columns.size(); ++col) {
          const PathColumn& c = columns[col];
          const std::string label = c.label + (c.trial->title.empty() ? "" : plain_text(c.trial->title) + ": ");
          const double left = 140 + static_cast<double>(col) * Fig10Layout::kColumnWidth;
          draw_view_panel(*c.trial, *c.obstacles, View::top, frame.top, left, top_bottom, l, label + "top view (x–y)");
          draw_view_panel(*c.trial, *c.obstacles, View::side, frame.side, left, side_bottom, l,
                          label + "side view (x–z)");
        }
        draw_fig10_legend(l);
      },
      png);
}

}  // namespace haptel::study
