// The study's statistics against values worked out independently: Shapiro–Wilk against R 4.2.2's
// shapiro.test (the same AS R94 algorithm, a separate implementation) and against W from the 1965 table
// of weights; the repeated-measures ANOVA against sums of squares worked by hand below, against R's
// aov(y ~ A*B + Error(s/(A*B))), and against paired t tests; the F survival function against closed
// forms; the study analysis on a list of trials small enough to count by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "study/stats.hpp"
#include "study/study_stats.hpp"

using namespace haptel::study;

namespace {

// ---- Shapiro–Wilk ------------------------------------------------------------------------------------

struct RReference {
  const char* name;
  std::vector<double> x;
  double W;  // R 4.2.2: shapiro.test(x)$statistic
  double p;  // R 4.2.2: shapiro.test(x)$p.value
};

std::vector<double> exp_quantiles(int n) {
  // R's ppoints(n) for n > 10: (i - 1/2) / n; the exponential quantile is -log(1 - q).
  std::vector<double> x;
  for (int i = 1; i <= n; ++i) x.push_back(-std::log(1.0 - (i - 0.5) / n));
  return x;
}

std::vector<double> golden_fractions(int n) {
  std::vector<double> x;
  for (int i = 1; i <= n; ++i) x.push_back(std::fmod(i * 0.6180339887498949, 1.0));
  return x;
}

std::vector<RReference> r_references() {
  std::vector<double> squares, logs;
  for (int i = 1; i <= 12; ++i) squares.push_back(double(i) * i);
  for (int i = 1; i <= 20; ++i) logs.push_back(std::log(double(i)));
  return {
      {"Shapiro & Wilk 1965 example",
       {148, 154, 158, 160, 161, 162, 166, 170, 182, 195, 236},
       0.7888146948,
       0.006703814057},
      {"n=3 exact", {0, 1, 3}, 0.9642857143, 0.636886845},
      {"n=4", {1, 2, 3, 10}, 0.8068856646, 0.1151529818},
      {"n=5", {2.1, 3.4, 1.9, 5.6, 4.4}, 0.9320849396, 0.6106559051},
      {"n=6", {1, 2, 4, 7, 11, 16}, 0.9269585517, 0.5568274514},
      {"n=7", {10, 12, 13, 15, 15.5, 20, 31}, 0.8377023508, 0.09456803834},
      {"n=10", {4.3, 5.1, 3.9, 6.2, 5.5, 4.8, 7.9, 5.0, 4.6, 5.3}, 0.8841985061, 0.1457557297},
      {"n=12 squares", squares, 0.9162924415, 0.2566734677},
      {"n=20 logs", logs, 0.8883490715, 0.02508029701},
      {"n=30 exponential quantiles", exp_quantiles(30), 0.8467233699, 0.0005298399977},
      {"n=100 golden-ratio fractions", golden_fractions(100), 0.9539556993, 0.001525928359},
  };
}

TEST(ShapiroWilk, MatchesRShapiroTest) {
  for (const auto& r : r_references()) {
    const ShapiroWilk sw = shapiro_wilk(r.x);
    ASSERT_TRUE(sw.ok()) << r.name << ": " << sw.reason;
    EXPECT_NEAR(sw.W, r.W, 1e-9) << r.name;
    EXPECT_NEAR(sw.p, r.p, 1e-8 + 1e-7 * r.p) << r.name;
  }
}

// Shapiro & Wilk (1965), Table 5: a_{n+1-i} for n = 4..11 (four decimals), largest weight first.
const std::vector<std::vector<double>> kTable1965 = {
    {0.6872, 0.1677},                          // n = 4
    {0.6646, 0.2413},                          // n = 5
    {0.6431, 0.2806, 0.0875},                  // n = 6
    {0.6233, 0.3031, 0.1401},                  // n = 7
    {0.6052, 0.3164, 0.1743, 0.0561},          // n = 8
    {0.5888, 0.3244, 0.1976, 0.0947},          // n = 9
    {0.5739, 0.3291, 0.2141, 0.1224, 0.0399},  // n = 10
    {0.5601, 0.3315, 0.2260, 0.1429, 0.0695},  // n = 11
};

TEST(ShapiroWilk, WeightsCloseToThe1965Table) {
  for (std::size_t n = 4; n <= 11; ++n) {
    const auto a = shapiro_wilk_coefficients(n);
    const auto& t = kTable1965[n - 4];
    double sum_sq = 0, sum = 0;
    for (double v : a) sum_sq += v * v, sum += v;
    EXPECT_NEAR(sum_sq, 1.0, 1e-12) << n;
    EXPECT_NEAR(sum, 0.0, 1e-12) << n;
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(a[i], -a[n - 1 - i]) << n;
    // Royston's approximation gives the largest weight to within 0.0002 of the table for these n and the
    // others to within 0.0014 (n = 4's a_3); a wrong sign or power in a correction polynomial moves a_n
    // by 0.015 (n = 4) to 0.05 (n = 11).
    for (std::size_t i = 0; i < t.size(); ++i)
      EXPECT_NEAR(a[n - 1 - i], t[i], i == 0 ? 0.0003 : 0.0015) << "n=" << n << " i=" << i;
  }
  const auto a3 = shapiro_wilk_coefficients(3);
  EXPECT_DOUBLE_EQ(a3[2], std::sqrt(0.5));
  EXPECT_EQ(a3[1], 0.0);
}

TEST(ShapiroWilk, The1965ExampleByHandWithTableWeights) {
  // Sorted: 148 154 158 160 161 162 166 170 182 195 236; mean 1892/11 = 172.
  // SS = 24² + 18² + 14² + 12² + 11² + 10² + 6² + 2² + 10² + 23² + 64² = 6226.
  // b = 0.5601·88 + 0.3315·41 + 0.2260·24 + 0.1429·10 + 0.0695·5 = 70.0808; W = b²/SS = 0.78884
  // (the paper's "W = 0.79", below its 1 % point 0.792 for n = 11).
  const double b = 0.5601 * 88 + 0.3315 * 41 + 0.2260 * 24 + 0.1429 * 10 + 0.0695 * 5;
  const double w_table = b * b / 6226.0;
  EXPECT_NEAR(w_table, 0.78884, 1e-5);
  const std::vector<double> x = {236, 148, 195, 154, 182, 158, 170, 160, 166, 161, 162};  // any order
  const ShapiroWilk sw = shapiro_wilk(x);
  EXPECT_NEAR(sw.W, w_table, 1e-4);  // 0.788815 (R) against 0.788840 from the table's weights
  EXPECT_LT(sw.p, 0.01);
}

// The standard normal quantile by bisection on erfc, so the tests share nothing with the library's.
double normal_quantile(double q) {
  double lo = -10, hi = 10;
  for (int k = 0; k < 200; ++k) {
    const double mid = (lo + hi) / 2;
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < q ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

// W' of Shapiro–Francia: the squared correlation of the sorted data with normal scores, which W tends to
// for large n. A second, simpler route to nearly the same number.
double blom_correlation_sq(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  std::vector<double> m(n);
  for (std::size_t i = 0; i < n; ++i) m[i] = normal_quantile((double(i + 1) - 0.375) / (double(n) + 0.25));
  double mx = 0, mm = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i] / double(n), mm += m[i] / double(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (m[i] - mm);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (m[i] - mm) * (m[i] - mm);
  }
  return sxy * sxy / (sxx * syy);
}

TEST(ShapiroWilk, CloseToTheCorrelationWithNormalScores) {
  std::mt19937 rng(7);
  for (int n : {20, 50, 200, 1000}) {
    std::vector<double> x;
    for (int i = 0; i < n; ++i) {
      // Sum of 12 uniforms: close to normal, portable (the raw mt19937 stream is fixed by the standard).
      double s = 0;
      for (int k = 0; k < 12; ++k) s += rng() / 4294967296.0;
      x.push_back(s);
    }
    // What both measure is the departure from normality, 1 - W: Royston's weights lean harder on the
    // extremes than the plain scores, so 1 - W runs up to a few tens of percent above 1 - W' (here
    // 0.071 vs 0.056 at n = 20, 0.0014 vs 0.0010 at n = 1000); a wrong normalisation of the weights or of
    // the sum of squares moves W far further.
    const double w = shapiro_wilk(x).W, w_prime = blom_correlation_sq(x);
    EXPECT_NEAR(1 - w, 1 - w_prime, 0.5 * (1 - w_prime)) << n;
  }
}

TEST(ShapiroWilk, Properties) {
  for (const auto& r : r_references()) {
    const ShapiroWilk sw = shapiro_wilk(r.x);
    EXPECT_GT(sw.W, 0.0);
    EXPECT_LE(sw.W, 1.0);
    EXPECT_GE(sw.p, 0.0);
    EXPECT_LE(sw.p, 1.0);
    std::vector<double> y;
    for (double v : r.x) y.push_back(-2.5 * v + 1e4);  // affine, with a reflection
    const ShapiroWilk swy = shapiro_wilk(y);
    EXPECT_NEAR(swy.W, sw.W, 1e-9) << r.name;
    EXPECT_NEAR(swy.p, sw.p, 1e-8) << r.name;
  }
  // Normal quantiles are as normal as data get: W is 1 - O(1e-3) and p near 1 (R: W = 0.99920357, p = 1).
  std::vector<double> z;
  for (int i = 1; i <= 50; ++i) z.push_back(normal_quantile((i - 0.5) / 50));
  const ShapiroWilk swz = shapiro_wilk(z);
  EXPECT_NEAR(swz.W, 0.9992035684, 1e-8);
  EXPECT_GT(swz.W, 0.998);
  EXPECT_GT(swz.p, 0.99);
  // Exponential data are clearly not normal.
  EXPECT_LT(shapiro_wilk(exp_quantiles(50)).p, 0.001);
}

TEST(ShapiroWilk, ThreeValuesExact) {
  // n = 3: W = ((x3 - x1)² / 2) / SS and P(W <= w) = (6/π)(asin(√w) - π/3) on [3/4, 1].
  // 0, 1, 3: SS = 42/9, (3²)/2 = 9/2, W = 27/28.
  const ShapiroWilk sw = shapiro_wilk(std::vector<double>{3, 0, 1});
  EXPECT_NEAR(sw.W, 27.0 / 28.0, 1e-14);
  EXPECT_NEAR(sw.p, 6 / std::numbers::pi * (std::asin(std::sqrt(27.0 / 28.0)) - std::numbers::pi / 3), 1e-12);
  // Equal spacing is W = 1 (p = 1); two equal values and one apart is the minimum W = 3/4 (p = 0).
  const ShapiroWilk even = shapiro_wilk(std::vector<double>{0, 1, 2});
  EXPECT_NEAR(even.W, 1.0, 1e-14);
  EXPECT_NEAR(even.p, 1.0, 1e-6);
  const ShapiroWilk lop = shapiro_wilk(std::vector<double>{0, 0, 1});
  EXPECT_NEAR(lop.W, 0.75, 1e-14);
  EXPECT_NEAR(lop.p, 0.0, 1e-6);
}

TEST(ShapiroWilk, RefusesWhatItCannotTest) {
  for (const std::vector<double>& x :
       std::vector<std::vector<double>>{{}, {1.0}, {1.0, 2.0}, {4, 4, 4, 4}, {1, 2, NAN}}) {
    const ShapiroWilk sw = shapiro_wilk(x);
    EXPECT_FALSE(sw.ok());
    EXPECT_TRUE(std::isnan(sw.W));
    EXPECT_TRUE(std::isnan(sw.p));
    EXPECT_FALSE(sw.reason.empty());
  }
  EXPECT_NE(shapiro_wilk(std::vector<double>{4, 4, 4}).reason.find("equal"), std::string::npos);
  EXPECT_FALSE(shapiro_wilk(std::vector<double>(5001, 1.0)).ok());
  EXPECT_THROW(shapiro_wilk_coefficients(2), std::invalid_argument);
  std::vector<double> big = golden_fractions(5000);
  EXPECT_TRUE(shapiro_wilk(big).ok());
}

// ---- the F distribution ------------------------------------------------------------------------------

TEST(FSurvival, ClosedForms) {
  for (double x : {0.1, 0.5, 1.0, 2.795, 5.713, 40.0}) {
    // F(1, 1) is the square of a Cauchy variable: P(X > x) = 1 - (2/π) atan(√x).
    EXPECT_NEAR(f_survival(x, 1, 1), 1 - 2 / std::numbers::pi * std::atan(std::sqrt(x)), 1e-12) << x;
    // F(2, ν): P(X > x) = (1 + 2x/ν)^(-ν/2).
    for (double nu : {3.0, 11.0, 30.0}) EXPECT_NEAR(f_survival(x, 2, nu), std::pow(1 + 2 * x / nu, -nu / 2), 1e-12);
    // F(1, 3) = t²(3): P = 2(1 - T₃(√x)), T₃(t) = 1/2 + (t/(√3(1 + t²/3)) + atan(t/√3))/π.
    const double t = std::sqrt(x);
    const double T3 = 0.5 + (t / (std::sqrt(3.0) * (1 + t * t / 3)) + std::atan(t / std::sqrt(3.0))) / std::numbers::pi;
    EXPECT_NEAR(f_survival(x, 1, 3), 2 * (1 - T3), 1e-12) << x;
  }
}

TEST(FSurvival, ThePapersFValues) {
  // R 4.2.2: pf(F, 1, 11, lower.tail = FALSE).
  EXPECT_NEAR(f_survival(2.795, 1, 11), 0.1227308289, 1e-9);  // printed as p = 0.001 in the paper
  EXPECT_NEAR(f_survival(5.713, 1, 11), 0.03584945241, 1e-10);
  EXPECT_NEAR(f_survival(5.474, 1, 11), 0.03919592034, 1e-10);
  EXPECT_NEAR(f_survival(11.788, 1, 11), 0.005589743531, 1e-11);
  EXPECT_NEAR(f_survival(25.933, 1, 11), 0.0003481347753, 1e-12);
  EXPECT_EQ(f_survival(std::numeric_limits<double>::infinity(), 1, 11), 0.0);
  EXPECT_TRUE(std::isnan(f_survival(NAN, 1, 11)));
  EXPECT_EQ(f_survival(0, 1, 11), 1.0);
}

// ---- the repeated-measures ANOVA --------------------------------------------------------------------

// y[s][A][B], 4 subjects: (A1B1, A1B2, A2B1, A2B2) = (3 5 6 10), (2 4 5 7), (4 4 7 9), (3 7 6 10).
//   Grand mean G = 92/16 = 5.75. Subject means 6, 4.5, 6, 6.5. A means 4, 7.5. B means 4.5, 7.
//   Cell means A1B1 3, A1B2 5, A2B1 6, A2B2 9.
//   SS_A  = n·b·Σ(A_i - G)² = 4·2·(1.75² + 1.75²) = 49
//   SS_B  = n·a·Σ(B_j - G)² = 4·2·(1.25² + 1.25²) = 25
//   SS_AB = n·Σ(AB_ij - A_i - B_j + G)² = 4·4·0.25² = 1
//   SS_S  = a·b·Σ(S_s - G)² = 4·(0.25² + 1.25² + 0.25² + 0.75²) = 9
//   subject×A means (4 8) (3 6) (4 8) (5 8): residuals SA - A - S + G are all ±0.25, SS_A×S = 2·8·0.0625 = 1
//   subject×B means (4.5 7.5) (3.5 5.5) (5.5 6.5) (4.5 8.5): residuals ±0.25 (×4), ±0.75 (×4),
//     SS_B×S = 2·(4·0.0625 + 4·0.5625) = 5
//   SS_total = Σy² - 92²/16 = 620 - 529 = 91, so SS_AB×S = 91 - 49 - 25 - 1 - 9 - 1 - 5 = 1.
//   F_A = 49/(1/3) = 147, F_B = 25/(5/3) = 15, F_AB = 1/(1/3) = 3, all on (1, 3).
//   Partial η²: 49/50, 25/30, 1/2. R's aov(... + Error(s/(A*B))) gives the same table, with
//   p = 0.00120770247027, 0.0304662916622, 0.181690113816.
RmData hand_data() { return {{{3, 5}, {6, 10}}, {{2, 4}, {5, 7}}, {{4, 4}, {7, 9}}, {{3, 7}, {6, 10}}}; }

TEST(RmAnova, HandWorkedTwoByTwo) {
  const RmAnova2 r = rm_anova_2way(hand_data());
  EXPECT_EQ(r.n_subjects, 4u);
  EXPECT_NEAR(r.grand_mean, 5.75, 1e-14);
  EXPECT_NEAR(r.ss_subjects, 9, 1e-12);
  const struct {
    const AnovaEffect& e;
    double ss, ss_err, F, p, eta;
  } want[] = {{r.a, 49, 1, 147, 0.00120770247027, 49.0 / 50},
              {r.b, 25, 5, 15, 0.0304662916622, 25.0 / 30},
              {r.ab, 1, 1, 3, 0.181690113816, 0.5}};
  for (const auto& w : want) {
    EXPECT_NEAR(w.e.ss, w.ss, 1e-12);
    EXPECT_NEAR(w.e.ss_error, w.ss_err, 1e-12);
    EXPECT_EQ(w.e.df1, 1);
    EXPECT_EQ(w.e.df2, 3);
    EXPECT_NEAR(w.e.F, w.F, 1e-10);
    EXPECT_NEAR(w.e.p, w.p, 1e-11);
    EXPECT_NEAR(w.e.partial_eta2, w.eta, 1e-12);
    EXPECT_TRUE(w.e.note.empty());
  }
}

TEST(RmAnova, MatchesRAovOnSixSubjectsAndOnThreeLevels) {
  // R 4.2.2, aov(y ~ A*B + Error(s/(A*B))).
  const RmData six = {{{0.61, 0.72}, {0.55, 0.80}}, {{0.42, 0.66}, {0.50, 0.71}}, {{0.77, 0.79}, {0.58, 0.95}},
                      {{0.35, 0.62}, {0.41, 0.60}}, {{0.58, 0.60}, {0.49, 0.83}}, {{0.66, 0.81}, {0.57, 0.74}}};
  const RmAnova2 r = rm_anova_2way(six);
  EXPECT_NEAR(r.a.F, 0.264578833693, 1e-10);
  EXPECT_NEAR(r.a.p, 0.62891193637, 1e-10);
  EXPECT_NEAR(r.b.F, 300.197368421, 1e-7);
  EXPECT_NEAR(r.b.p, 1.17330243989e-05, 1e-14);
  EXPECT_NEAR(r.ab.F, 2.60554885404, 1e-9);
  EXPECT_NEAR(r.ab.p, 0.167410542121, 1e-10);
  EXPECT_EQ(r.a.df2, 5);
  // 3 × 2 levels, 5 subjects: df (2, 8), (1, 4), (2, 8).
  const RmData a3b2 = {{{5, 7}, {6, 9}, {8, 12}},
                       {{4, 6}, {6, 7}, {7, 10}},
                       {{6, 6}, {5, 9}, {9, 13}},
                       {{3, 5}, {4, 8}, {6, 9}},
                       {{5, 8}, {7, 8}, {8, 11}}};
  const RmAnova2 q = rm_anova_2way(a3b2);
  EXPECT_NEAR(q.a.ss, 73.8666666667, 1e-9);
  EXPECT_NEAR(q.a.ss_error, 4.4666666667, 1e-9);
  EXPECT_NEAR(q.a.F, 66.1492537313, 1e-9);
  EXPECT_NEAR(q.a.p, 1.05717709334e-05, 1e-14);
  EXPECT_EQ(q.a.df1, 2);
  EXPECT_EQ(q.a.df2, 8);
  EXPECT_NEAR(q.b.F, 178.941176471, 1e-8);
  EXPECT_NEAR(q.b.p, 0.00018060149079, 1e-13);
  EXPECT_EQ(q.b.df2, 4);
  EXPECT_NEAR(q.ab.F, 1.9793814433, 1e-9);
  EXPECT_NEAR(q.ab.p, 0.200269552837, 1e-10);
  EXPECT_NEAR(q.ss_subjects, 21.5333333333, 1e-9);
}

// Paired t statistic of d (mean / (sd / √n)).
double paired_t(const std::vector<double>& d) { return mean(d) / (sample_sd(d) / std::sqrt(double(d.size()))); }

TEST(RmAnova, MainEffectsAndInteractionAreSquaredPairedT) {
  std::mt19937 rng(2024);
  const auto u = [&] { return rng() / 4294967296.0; };
  for (int n : {3, 8, 12}) {
    RmData y(n, std::vector<std::vector<double>>(2, std::vector<double>(2)));
    std::vector<double> dA, dB, dAB;
    for (int s = 0; s < n; ++s) {
      for (auto& row : y[s])
        for (double& v : row) v = 10 * u() + 3 * s;
      const auto& c = y[s];
      // The subject-wise marginal means of each factor, and the interaction contrast.
      dA.push_back((c[1][0] + c[1][1]) / 2 - (c[0][0] + c[0][1]) / 2);
      dB.push_back((c[0][1] + c[1][1]) / 2 - (c[0][0] + c[1][0]) / 2);
      dAB.push_back(c[0][0] - c[0][1] - c[1][0] + c[1][1]);
    }
    const RmAnova2 r = rm_anova_2way(y);
    EXPECT_NEAR(r.a.F, std::pow(paired_t(dA), 2), 1e-9 * r.a.F) << n;
    EXPECT_NEAR(r.b.F, std::pow(paired_t(dB), 2), 1e-9 * r.b.F) << n;
    EXPECT_NEAR(r.ab.F, std::pow(paired_t(dAB), 2), 1e-9 * r.ab.F) << n;
    for (const AnovaEffect* e : {&r.a, &r.b, &r.ab}) {
      EXPECT_EQ(e->df1, 1);
      EXPECT_EQ(e->df2, n - 1);
      EXPECT_DOUBLE_EQ(e->p, f_survival(e->F, 1, n - 1));
      EXPECT_NEAR(e->partial_eta2, e->ss / (e->ss + e->ss_error), 1e-15);
    }
  }
}

TEST(RmAnova, ZeroErrorTermIsInfiniteOrUndefinedNotACrash) {
  // Every subject has A2 - A1 = 2 and no B effect at all: SS_A×S = 0 with SS_A > 0 (F = ∞), and
  // SS_B = SS_B×S = 0 (F undefined); the interaction too.
  const RmData y = {{{1, 1}, {3, 3}}, {{2, 2}, {4, 4}}, {{5, 5}, {7, 7}}};
  const RmAnova2 r = rm_anova_2way(y);
  EXPECT_NEAR(r.a.ss, 12, 1e-12);
  EXPECT_TRUE(std::isinf(r.a.F));
  EXPECT_EQ(r.a.p, 0.0);
  EXPECT_EQ(r.a.partial_eta2, 1.0);
  EXPECT_FALSE(r.a.note.empty());
  EXPECT_TRUE(std::isnan(r.b.F));
  EXPECT_TRUE(std::isnan(r.b.p));
  EXPECT_FALSE(r.b.note.empty());
  EXPECT_TRUE(std::isnan(r.ab.F));
  // Everything equal: nothing to test, but still no crash.
  const RmAnova2 flat = rm_anova_2way({{{2, 2}, {2, 2}}, {{2, 2}, {2, 2}}});
  EXPECT_TRUE(std::isnan(flat.a.F));
}

TEST(RmAnova, RefusesIncompleteData) {
  EXPECT_THROW(rm_anova_2way({{{1, 2}, {3, 4}}}), std::invalid_argument);                      // one subject
  EXPECT_THROW(rm_anova_2way({{{1, 2}, {3, 4}}, {{1, 2}, {3}}}), std::invalid_argument);       // ragged
  EXPECT_THROW(rm_anova_2way({{{1, 2}}, {{1, 2}}}), std::invalid_argument);                    // one level of A
  EXPECT_THROW(rm_anova_2way({{{1, 2}, {3, NAN}}, {{1, 2}, {3, 4}}}), std::invalid_argument);  // not finite
}

// ---- helpers -----------------------------------------------------------------------------------------

TEST(Helpers, ArcsineMeanSd) {
  EXPECT_EQ(arcsine_sqrt(0), 0.0);
  EXPECT_NEAR(arcsine_sqrt(1), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(arcsine_sqrt(0.5), std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(arcsine_sqrt(0.25), std::numbers::pi / 6, 1e-15);
  EXPECT_THROW(arcsine_sqrt(1.01), std::invalid_argument);
  EXPECT_THROW(arcsine_sqrt(NAN), std::invalid_argument);
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};  // mean 5, Σ(x - 5)² = 32, SD = √(32/7)
  EXPECT_DOUBLE_EQ(mean(x), 5);
  EXPECT_NEAR(sample_sd(x), std::sqrt(32.0 / 7), 1e-14);
  EXPECT_TRUE(std::isnan(mean(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(sample_sd(std::vector<double>{1})));
}

// ---- the study analysis ------------------------------------------------------------------------------

// Four subjects, two trials (targets A and B) per condition. Successes per condition (SW SN HW HN), of 2:
//   subject 1: 2 1 1 0    subject 2: 2 1 2 1    subject 3: 1 1 2 1    subject 4: 2 2 2 2
// When one of two succeeds it is target A. Rates per condition over subjects:
//   SW (1, 1, .5, 1) → .875, SN (.5, .5, .5, 1) → .625, HW (.5, 1, 1, 1) → .875, HN (0, .5, .5, 1) → .5;
//   W = .875, N = .5625 (pooled: 14/16 and 9/16), change (.875 - .5625)/.5625 = +55.56 %.
// Completion time of a success: 100 + 10·subject + (SW 0, SN 20, HW 10, HN 30) + (A -5, B +5).
//   Subject 1 has no success in HN: excluded. Subject means (SW SN HW HN):
//   2: 120 135 130 145   3: 125 145 140 155   4: 140 160 150 170 → SW 128.33, SN 146.67, HW 140, HN 156.67;
//   19 successful trials of subjects 2-4 enter the ANOVA, 23 successes in all.
// max‖τ_k‖ = 10 + s + 5·[N] + 3·[hard] + 0.5·s·[N]·[hard] ± 1 (A -, B +): the targets average out.
const int kSuccesses[4][4] = {{2, 1, 1, 0}, {2, 1, 2, 1}, {1, 1, 2, 1}, {2, 2, 2, 2}};
const char* kFeedback[4] = {"W", "N", "W", "N"};
const char* kEnvironment[4] = {"soft", "soft", "hard", "hard"};
const double kTimeOffset[4] = {0, 20, 10, 30};

double tau_mean(int s, int fb, int env) { return 10 + s + 5 * fb + 3 * env + 0.5 * s * fb * env; }

std::vector<TrialRecord> synthetic_trials(bool with_truth) {
  std::vector<TrialRecord> out;
  for (int s = 1; s <= 4; ++s)
    for (int k = 0; k < 4; ++k)
      for (int t = 0; t < 2; ++t) {
        TrialRecord r;
        r.subject = s;
        r.feedback = kFeedback[k];
        r.environment = kEnvironment[k];
        r.target = t == 0 ? "A" : "B";
        r.repetition = 1;
        r.success = t < kSuccesses[s - 1][k];
        r.outcome = r.success ? "success" : "protective_stop";
        const double sign = t == 0 ? -1 : 1;
        r.completion_time_s = r.success ? 100 + 10 * s + kTimeOffset[k] + 5 * sign : -1;
        r.max_tau_k_norm = tau_mean(s, k % 2, k / 2) + sign;
        r.max_f_w_norm = 2 + 0.3 * s + 4 * (k % 2) + 0.1 * (k / 2) * s + 0.2 * sign;
        if (with_truth) {
          // Subject 1's hard/no-feedback trials have no true force: excluded from that twin only.
          r.true_max_tau_k_norm = s == 1 && k == 3 ? -1 : r.max_tau_k_norm * 0.9;
          r.true_max_f_w_norm = -1;  // unknown everywhere: the twin is listed without an ANOVA
        }
        r.dir = "trial_s" + std::to_string(s) + "_" + std::to_string(k) + std::to_string(t);
        out.push_back(r);
      }
  return out;
}

TEST(StudyStats, AveragesPerSubjectAndCondition) {
  const StudyStats s = analyse_study(synthetic_trials(false));
  EXPECT_EQ(s.n_trials, 32u);
  EXPECT_EQ(s.n_subjects, 4u);
  ASSERT_EQ(s.metrics.size(), 4u);  // no true forces known: no twins
  const MetricSummary& succ = *find_metric(s, "success");
  EXPECT_TRUE(succ.arcsine);
  EXPECT_EQ(succ.subjects.size(), 4u);
  EXPECT_EQ(succ.n_trials, 32u);
  const double rates[4] = {0.875, 0.625, 0.875, 0.5};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(succ.cells[k].label, kConditionLabels[k]);
    EXPECT_NEAR(succ.cells[k].mean, rates[k], 1e-15);
  }
  EXPECT_NEAR(succ.cells[0].sd, 0.25, 1e-15);  // (1, 1, .5, 1): Σ(x - .875)² = 3·.015625 + .140625 = .1875
  // The ANOVA and Shapiro–Wilk see asin(√rate), factor A = feedback, B = environment.
  const double per_subject[4][4] = {{1, .5, .5, 0}, {1, .5, 1, .5}, {.5, .5, 1, .5}, {1, 1, 1, 1}};
  RmData y;
  std::vector<double> sn;
  for (const auto& r : per_subject) {
    y.push_back({{arcsine_sqrt(r[0]), arcsine_sqrt(r[2])}, {arcsine_sqrt(r[1]), arcsine_sqrt(r[3])}});
    sn.push_back(arcsine_sqrt(r[1]));
  }
  const RmAnova2 want = rm_anova_2way(y);
  ASSERT_TRUE(succ.anova);
  EXPECT_NEAR(succ.anova->a.F, want.a.F, 1e-12);
  EXPECT_NEAR(succ.anova->b.F, want.b.F, 1e-12);
  EXPECT_NEAR(succ.anova->ab.F, want.ab.F, 1e-12);
  EXPECT_NE(want.a.F, want.b.F);  // so a swap of the factors would show
  EXPECT_NEAR(succ.cells[1].normality.W, shapiro_wilk(sn).W, 1e-15);

  const MetricSummary& tau = *find_metric(s, "max_tau_k_norm");
  RmData yt;
  for (int subj = 1; subj <= 4; ++subj)
    yt.push_back({{tau_mean(subj, 0, 0), tau_mean(subj, 0, 1)}, {tau_mean(subj, 1, 0), tau_mean(subj, 1, 1)}});
  const RmAnova2 wt = rm_anova_2way(yt);
  ASSERT_TRUE(tau.anova);
  EXPECT_NEAR(tau.anova->a.F, wt.a.F, 1e-9 * wt.a.F);
  EXPECT_NEAR(tau.anova->b.F, wt.b.F, 1e-9 * wt.b.F);
  EXPECT_NEAR(tau.cells[3].mean, (tau_mean(1, 1, 1) + tau_mean(2, 1, 1) + tau_mean(3, 1, 1) + tau_mean(4, 1, 1)) / 4,
              1e-12);
}

TEST(StudyStats, CompletionTimeExcludesASubjectWithoutSuccessInACondition) {
  const StudyStats s = analyse_study(synthetic_trials(false));
  const MetricSummary& t = *find_metric(s, "completion_time_s");
  EXPECT_EQ(t.subjects, (std::vector<int>{2, 3, 4}));
  ASSERT_EQ(t.excluded.size(), 1u);
  EXPECT_EQ(t.excluded[0].subject, 1);
  EXPECT_NE(t.excluded[0].reason.find("no successful trial in HN"), std::string::npos) << t.excluded[0].reason;
  EXPECT_EQ(t.n_trials, 19u);
  EXPECT_EQ(t.trials_n, 23u);
  const double want[4] = {(120 + 125 + 140) / 3.0, (135 + 145 + 160) / 3.0, 140, (145 + 155 + 170) / 3.0};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(t.cells[k].mean, want[k], 1e-12) << k;
  ASSERT_TRUE(t.anova);
  EXPECT_EQ(t.anova->a.df2, 2);
  EXPECT_TRUE(find_metric(s, "success")->excluded.empty());
}

TEST(StudyStats, SuccessChangePercent) {
  const StudyStats s = analyse_study(synthetic_trials(false));
  EXPECT_NEAR(s.success_rate_W, 0.875, 1e-15);
  EXPECT_NEAR(s.success_rate_N, 0.5625, 1e-15);
  ASSERT_TRUE(s.success_change_percent);
  EXPECT_NEAR(*s.success_change_percent, 500.0 / 9, 1e-12);
  // Nothing succeeds without feedback: the change is undefined, not infinite.
  auto trials = synthetic_trials(false);
  for (auto& r : trials)
    if (r.feedback == "N") r.success = false, r.completion_time_s = -1;
  const StudyStats z = analyse_study(trials);
  EXPECT_FALSE(z.success_change_percent);
  EXPECT_EQ(z.success_rate_N, 0.0);
  // Completion time then has no subject left: no ANOVA, everybody excluded, no crash.
  const MetricSummary& t = *find_metric(z, "completion_time_s");
  EXPECT_FALSE(t.anova);
  EXPECT_EQ(t.excluded.size(), 4u);
  EXPECT_FALSE(t.anova_note.empty());
  EXPECT_FALSE(render_markdown(z).empty());
}

TEST(StudyStats, TrueForceTwinsWhenKnown) {
  const StudyStats s = analyse_study(synthetic_trials(true));
  ASSERT_EQ(s.metrics.size(), 6u);
  const MetricSummary& tt = *find_metric(s, "true_max_tau_k_norm");
  EXPECT_EQ(tt.subjects, (std::vector<int>{2, 3, 4}));
  ASSERT_EQ(tt.excluded.size(), 1u);
  EXPECT_NE(tt.excluded[0].reason.find("HN"), std::string::npos);
  EXPECT_NEAR(tt.cells[0].mean, 0.9 * (tau_mean(2, 0, 0) + tau_mean(3, 0, 0) + tau_mean(4, 0, 0)) / 3, 1e-12);
  const MetricSummary& tf = *find_metric(s, "true_max_f_w_norm");
  EXPECT_FALSE(tf.anova);
  EXPECT_EQ(tf.excluded.size(), 4u);
}

TEST(StudyStats, RejectsUnknownConditions) {
  auto trials = synthetic_trials(false);
  trials[5].feedback = "X";
  EXPECT_THROW(analyse_study(trials), std::invalid_argument);
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(StudyStats, WritesJsonAndMarkdownWithThePapersValues) {
  const auto dir = std::filesystem::temp_directory_path() / ("haptel_study_stats_" + std::to_string(getpid())) / "out";
  const StudyStats s = analyse_study(synthetic_trials(true));
  write_stats(dir, s);
  const auto j = nlohmann::json::parse(read_text(dir / "stats.json"));
  EXPECT_EQ(j["n_trials"], 32);
  EXPECT_EQ(j["n_subjects"], 4);
  EXPECT_NEAR(j["success_change_percent"].get<double>(), 500.0 / 9, 1e-9);
  const auto& succ = j["metrics"]["success"];
  EXPECT_EQ(succ["transform"], "arcsine_sqrt");
  EXPECT_EQ(succ["n_subjects"], 4);
  EXPECT_NEAR(succ["cells"]["HN"]["mean"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(succ["anova"]["feedback"]["df1"], 1);
  EXPECT_EQ(succ["anova"]["feedback"]["df2"], 3);
  EXPECT_NEAR(succ["anova"]["feedback"]["F"].get<double>(), s.metrics[0].anova->a.F, 1e-12);
  EXPECT_TRUE(succ["cells"]["SW"]["shapiro_wilk"].contains("W"));
  EXPECT_EQ(succ["paper"]["feedback"]["F"], 2.795);
  EXPECT_NEAR(succ["paper"]["feedback"]["p_from_F"].get<double>(), 0.1227308289, 1e-9);
  EXPECT_EQ(succ["paper"]["feedback"]["consistent"], false);
  EXPECT_EQ(succ["paper"]["environment"]["consistent"], true);
  const auto& time = j["metrics"]["completion_time_s"];
  ASSERT_EQ(time["excluded"].size(), 1u);
  EXPECT_EQ(time["excluded"][0]["subject"], 1);
  EXPECT_EQ(time["n_trials"], 19);
  EXPECT_EQ(time["paper"]["over_trials"]["mean"], 105.42);
  EXPECT_TRUE(j["metrics"]["true_max_f_w_norm"]["anova"].is_null());
  EXPECT_EQ(j["metrics"]["max_f_w_norm"]["paper"]["feedback"]["F"], 25.933);

  const std::string md = read_text(dir / "stats.md");
  EXPECT_EQ(md, render_markdown(s));
  for (const char* want : {"| SW |",
                           "| HN |",
                           "F(1, 11) = 2.795",
                           "0.001",
                           "0.1227",
                           "inconsistent",
                           "F(1, 11) = 5.713",
                           "0.036",
                           "F(1, 11) = 5.474",
                           "0.039",
                           "F(1, 11) = 11.788",
                           "0.006",
                           "F(1, 11) = 25.933",
                           "< 0.001",
                           "105.42 ± 59.70",
                           "+111 %",
                           "+55.6 %",
                           "excluded: subject 1",
                           "F(1, 3) = ",
                           "F(1, 2) = ",
                           "partial η²"})
    EXPECT_NE(md.find(want), std::string::npos) << want;
  // Only the paper's feedback effect on success is inconsistent.
  std::size_t count = 0;
  for (std::size_t at = md.find("inconsistent"); at != std::string::npos; at = md.find("inconsistent", at + 1)) ++count;
  EXPECT_EQ(count, 1u);
  std::filesystem::remove_all(dir.parent_path());
}

}  // namespace
