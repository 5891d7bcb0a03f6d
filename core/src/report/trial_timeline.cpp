#include "report/trial_timeline.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "plot/plot_file.hpp"

namespace haptel::report {

namespace {

using plot::Colour;
using Series = std::vector<double>;

constexpr int kWidth = 1400;
constexpr int kHeight = 1700;
constexpr int kPanels = 5;

Series norm3(const log::LogTable& log, const std::string& prefix, const char* const (&axes)[3]) {
  const Series& x = log.column(prefix + axes[0]);
  const Series& y = log.column(prefix + axes[1]);
  const Series& z = log.column(prefix + axes[2]);
  Series out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = std::sqrt(x[i] * x[i] + y[i] * y[i] + z[i] * z[i]);
  return out;
}

Series joint_norm(const log::LogTable& log, const std::string& prefix) {
  Series out(log.rows(), 0.0);
  for (int j = 1; j <= 6; ++j) {
    const Series& c = log.column(prefix + std::to_string(j));
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += c[i] * c[i];
  }
  for (double& v : out) v = std::sqrt(v);
  return out;
}

double finite_max(const Series& s, double floor) {
  double m = floor;
  for (double v : s)
    if (std::isfinite(v)) m = std::max(m, v);
  return m;
}

bool any_finite(const Series& s) {
  return std::any_of(s.begin(), s.end(), [](double v) { return std::isfinite(v); });
}

constexpr std::size_t kMaxPoints = 2000;  // per trace: a long trial would make an SVG of many megabytes

// The line through the finite samples; a gap (NaN) breaks it. A long trace keeps each bucket's lowest
// and highest sample, so a one-cycle spike still shows.
void trace(const Series& t, const Series& y, Colour colour, int style = 1, double width = 1.5) {
  plcol0(colour);
  pllsty(style);
  plwidth(width);
  const std::size_t n = std::min(t.size(), y.size());
  const std::size_t bucket = std::max<std::size_t>(1, (2 * n + kMaxPoints - 1) / kMaxPoints);
  Series xs, ys;
  auto flush = [&] {
    if (xs.size() > 1) plot::polyline(xs, ys);
    xs.clear(), ys.clear();
  };
  for (std::size_t b = 0; b < n; b += bucket) {
    std::size_t lo = n, hi = n;
    bool gap = false;
    for (std::size_t i = b; i < std::min(n, b + bucket); ++i) {
      if (!std::isfinite(y[i])) {
        gap = true;
        continue;
      }
      if (lo == n || y[i] < y[lo]) lo = i;
      if (hi == n || y[i] > y[hi]) hi = i;
    }
    if (gap || lo == n) flush();
    if (lo == n) continue;
    for (std::size_t i : {std::min(lo, hi), std::max(lo, hi)}) {
      if (!xs.empty() && xs.back() == t[i] && ys.back() == y[i]) continue;
      xs.push_back(t[i]), ys.push_back(y[i]);
    }
  }
  flush();
  pllsty(1);
  plwidth(1.0);
}

// Shades the intervals where a 0/1 column is 1 (the ground truth's contacts), from y0 to y1.
void shade(const Series& t, const Series& flag, double y0, double y1, Colour colour) {
  plcol0(colour);
  for (std::size_t i = 0; i < flag.size();) {
    if (!(flag[i] > 0.5)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < flag.size() && flag[j + 1] > 0.5) ++j;
    const double xa = t[i], xb = j + 1 < t.size() ? t[j + 1] : t[j];
    const double x[4] = {xa, xb, xb, xa}, y[4] = {y0, y0, y1, y1};
    plfill(4, x, y);
    i = j + 1;
  }
}

struct Legend {
  Colour colour;
  int style;
  const char* text;
};

// Viewport of panel k (0 at the top), in page fractions, leaving room for the axis labels.
void panel(int k, double t0, double t1, double y0, double y1, const char* ylabel, const char* title) {
  const double top = 0.965, bottom = 0.05, gap = 0.035;
  const double h = (top - bottom - gap * (kPanels - 1)) / kPanels;
  const double y_hi = top - k * (h + gap);
  plvpor(0.08, 0.97, y_hi - h, y_hi);
  plwind(t0, t1, y0, y1);
  plcol0(plot::kBlack);
  plot::text_size(0.85);
  plmtex("t", 0.8, 0.0, 0.0, title);
  plmtex("l", 4.2, 0.5, 0.5, ylabel);
  plot::text_size(1.0);
}

void box(bool last) {
  plcol0(plot::kBlack);
  plbox(last ? "bcnst" : "bcst", 0, 0, "bcnstv", 0, 0);
  if (last) plmtex("b", 3.0, 0.5, 0.5, "t (s)");
}

// A key along the panel's top edge, inside it: a sample line and its text per entry.
void key(const std::vector<Legend>& entries, double t0, double t1, double y1) {
  plot::text_size(0.72);
  const double span = t1 - t0;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const double x = t0 + span * (0.01 + 0.24 * static_cast<double>(k));
    const double y = y1 * 0.9;
    plcol0(entries[k].colour);
    pllsty(entries[k].style);
    plwidth(2.0);
    plot::polyline({x, x + 0.03 * span}, {y, y});
    pllsty(1);
    plwidth(1.0);
    plcol0(plot::kBlack);
    plptex(x + 0.035 * span, y, 1, 0, 0, entries[k].text);
  }
  plot::text_size(1.0);
}

}  // namespace

void write_trial_timeline(const log::LogTable& log, const std::string& dir, bool png) {
  const Series& t = log.column("t");
  const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() ? 1.0 : std::max(t.back(), t0 + 1e-3);
  const char* const force_axes[3] = {"_fx", "_fy", "_fz"};
  const Series tau_k = joint_norm(log, "tau_k");
  const Series f_w = norm3(log, "ww", force_axes);
  const Series f_k = norm3(log, "wk", force_axes);
  const Series& gt_arm = log.column("gt_arm");
  const Series& gt_hand = log.column("gt_hand");
  const Series& gt_f = log.column("gt_f");
  const bool truth = any_finite(gt_arm);

  plot::write_figure(
      dir, "timeline", kWidth, kHeight,
      [&] {
        const double tau_top = 1.15 * finite_max(tau_k, 1.0);
        panel(0, t0, t1, 0, tau_top, "N·m", "(a) arm: |τ_k| estimated; shaded: the simulation's arm contacts");
        if (truth) shade(t, gt_arm, 0, tau_top, plot::kSN);
        trace(t, tau_k, plot::kArm);
        box(false);

        const double f_top = 1.15 * std::max({finite_max(f_w, 1.0), finite_max(f_k, 1.0), finite_max(gt_f, 1.0)});
        panel(1, t0, t1, 0, f_top, "N", "(b) forces: |f_w| (hand), |f_k| (arm) estimated; shaded: the hand's contacts");
        if (truth) shade(t, gt_hand, 0, f_top, plot::kHN);
        trace(t, f_w, plot::kHand);
        trace(t, f_k, plot::kArm);
        if (any_finite(gt_f)) trace(t, gt_f, plot::kGrey, 2, 1.2);
        key({{plot::kHand, 1, "|f_w| hand/wrist"},
             {plot::kArm, 1, "|f_k| arm"},
             {plot::kGrey, 2, "true |F| (simulation)"}},
            t0, t1, f_top);
        box(false);

        panel(2, t0, t1, -0.2, 4.6, "", "(c) channels: estimated (solid) and true contact (dashed)");
        const auto lane = [&](const Series& s, double base, Colour c, int style) {
          Series y(s.size());
          for (std::size_t i = 0; i < s.size(); ++i)
            y[i] = std::isfinite(s[i]) ? base + 0.8 * (s[i] > 0.5) : std::nan("");
          trace(t, y, c, style, 2.0);
        };
        lane(log.column("ua_on"), 3.4, plot::kArm, 1);
        if (truth) lane(gt_arm, 2.4, plot::kArm, 2);
        lane(log.column("fa_on"), 1.2, plot::kHand, 1);
        if (truth) lane(gt_hand, 0.2, plot::kHand, 2);
        plcol0(plot::kBlack);
        plot::text_size(0.72);
        plptex(t0 + 0.005 * (t1 - t0), 4.35, 1, 0, 0, "upper-arm armband (arm)");
        plptex(t0 + 0.005 * (t1 - t0), 2.15, 1, 0, 0, "forearm armband (hand/wrist)");
        plot::text_size(1.0);
        plcol0(plot::kBlack);
        plbox("bcst", 0, 0, "bc", 0, 0);

        panel(3, t0, t1, 0, 270, "0–255", "(d) motor values sent (Eq. 14): forearm 1–4 red, upper arm 1–4 blue");
        const Colour fa_colours[4] = {plot::kHand, plot::kHW, plot::kHN, plot::kOrange};
        const Colour ua_colours[4] = {plot::kArm, plot::kSW, plot::kSN, plot::kPurple};
        for (int m = 1; m <= 4; ++m) {
          trace(t, log.column("fa_m" + std::to_string(m)), fa_colours[m - 1]);
          trace(t, log.column("ua_m" + std::to_string(m)), ua_colours[m - 1], 2);
        }
        box(false);

        panel(4, t0, t1, -0.3, 7.3, "",
              "(e) isolation (most distal joint with τ_k, 0 none), clutch (shaded), safety code");
        shade(t, log.column("clutch"), -0.3, 7.3, plot::kSoftFill);
        trace(t, log.column("iso"), plot::kArm, 1, 2.0);
        trace(t, log.column("safety"), plot::kHand, 2, 2.0);
        key({{plot::kArm, 1, "isolation (joint)"}, {plot::kHand, 2, "safety code"}}, t0, t1, 7.3);
        box(true);
      },
      png);
}

}  // namespace haptel::report
