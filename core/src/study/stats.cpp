#include "study/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>

namespace haptel::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// c[0] + c[1] x + c[2] x^2 + ...
template <std::size_t N>
double poly(const double (&c)[N], double x) {
  double r = 0;
  for (std::size_t k = N; k-- > 0;) r = r * x + c[k];
  return r;
}

// Royston (1992, 1995): corrections in u = 1/sqrt(n) that turn the normalised normal scores of the
// two most extreme order statistics into their Shapiro–Wilk weights.
constexpr double kWeightN[] = {0.0, 0.221157, -0.147981, -2.071190, 4.434685, -2.706056};
constexpr double kWeightN1[] = {0.0, 0.042981, -0.293762, -1.752461, 5.682633, -3.582633};

// Royston (1992) p-value: log(1 - W) (after a log transform for small n) is close to normal, with a
// mean and log-SD that are polynomials in n (4 <= n <= 11) or in log n (n >= 12).
constexpr double kSmallGamma[] = {-2.273, 0.459};
constexpr double kSmallMean[] = {0.5440, -0.39978, 0.025054, -6.714e-4};
constexpr double kSmallLogSd[] = {1.3822, -0.77857, 0.062767, -0.0020322};
constexpr double kLargeMean[] = {-1.5861, -0.31082, -0.083751, 0.0038915};
constexpr double kLargeLogSd[] = {-0.4803, -0.082676, 0.0030302};

constexpr std::size_t kMinN = 3;
constexpr std::size_t kMaxN = 5000;

double normal_upper_tail(double z, double mu, double sigma) {
  if (std::isnan(z)) return kNaN;
  if (z == -kInf) return 1.0;
  if (z == kInf) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(mu, sigma), z));
}

double shapiro_wilk_p(double W, std::size_t n) {
  if (n == 3) {
    // Exact: W >= 3/4 for n = 3, and P(W <= w) = (6/pi) (asin(sqrt(w)) - pi/3).
    const double p = 6.0 / std::numbers::pi * (std::asin(std::sqrt(std::min(W, 1.0))) - std::numbers::pi / 3.0);
    return std::clamp(p, 0.0, 1.0);
  }
  if (W >= 1.0) return 1.0;
  const double an = static_cast<double>(n);
  double z = std::log1p(-W);
  if (n <= 11) {
    const double gamma = poly(kSmallGamma, an);
    // Beyond gamma the small-sample transform is undefined; W is then far in the lower tail. R returns
    // this same token value, so ours compare equal.
    if (z >= gamma) return 1e-99;
    z = -std::log(gamma - z);
    return normal_upper_tail(z, poly(kSmallMean, an), std::exp(poly(kSmallLogSd, an)));
  }
  const double ln = std::log(an);
  return normal_upper_tail(z, poly(kLargeMean, ln), std::exp(poly(kLargeLogSd, ln)));
}

}  // namespace

std::vector<double> shapiro_wilk_coefficients(std::size_t n) {
  if (n < kMinN || n > kMaxN)
    throw std::invalid_argument("Shapiro-Wilk weights need 3 <= n <= 5000, not n = " + std::to_string(n));
  std::vector<double> a(n, 0.0);
  if (n == 3) {
    a[0] = -std::sqrt(0.5);
    a[2] = std::sqrt(0.5);
    return a;
  }
  // Blom-type normal scores of the lower half; the upper half mirrors them and an odd middle one is 0,
  // which keeps the weights exactly antisymmetric.
  const std::size_t half = n / 2;
  const boost::math::normal_distribution<double> std_normal;
  std::vector<double> m(half);
  double mm = 0;
  for (std::size_t i = 0; i < half; ++i) {
    m[i] = boost::math::quantile(std_normal, (static_cast<double>(i + 1) - 0.375) / (static_cast<double>(n) + 0.25));
    mm += 2.0 * m[i] * m[i];
  }
  const double u = 1.0 / std::sqrt(static_cast<double>(n));
  const double root_mm = std::sqrt(mm);
  // Weights of the largest values (positive; m[0] is the most negative score).
  const double an = -m[0] / root_mm + poly(kWeightN, u);
  double rest_m = mm - 2.0 * m[0] * m[0];
  double rest_a = 1.0 - 2.0 * an * an;
  std::size_t first_plain = 1;
  a[n - 1] = an;
  if (n > 5) {
    const double an1 = -m[1] / root_mm + poly(kWeightN1, u);
    rest_m -= 2.0 * m[1] * m[1];
    rest_a -= 2.0 * an1 * an1;
    a[n - 2] = an1;
    first_plain = 2;
  }
  // The inner weights are the scores rescaled so that the whole vector has unit length.
  const double scale = std::sqrt(rest_m / rest_a);
  for (std::size_t i = first_plain; i < half; ++i) a[n - 1 - i] = -m[i] / scale;
  for (std::size_t i = 0; i < half; ++i) a[i] = -a[n - 1 - i];
  return a;
}

ShapiroWilk shapiro_wilk(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < kMinN) return {kNaN, kNaN, "n = " + std::to_string(n) + " < 3"};
  if (n > kMaxN) return {kNaN, kNaN, "n = " + std::to_string(n) + " > 5000, outside Royston's approximation"};
  if (!std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); }))
    return {kNaN, kNaN, "a value is not finite"};
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  // Differences below this are rounding noise of the values' own magnitude, not spread.
  const double magnitude = std::max(std::abs(s.front()), std::abs(s.back()));
  if (s.back() - s.front() <= 1e-12 * magnitude) return {kNaN, kNaN, "all values are equal"};
  // Centring first keeps the squares small when the values sit far from 0; the weights sum to 0, so the
  // numerator does not change.
  const double xbar = mean(s);
  const std::vector<double> a = shapiro_wilk_coefficients(n);
  double num = 0, ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = s[i] - xbar;
    num += a[i] * d;
    ss += d * d;
  }
  const double W = std::min(1.0, num * num / ss);
  return {W, shapiro_wilk_p(W, n), ""};
}

namespace {

void check_rm_data(const RmData& y) {
  if (y.size() < 2) throw std::invalid_argument("repeated-measures ANOVA needs at least 2 subjects");
  const std::size_t a = y[0].size();
  const std::size_t b = a ? y[0][0].size() : 0;
  if (a < 2 || b < 2) throw std::invalid_argument("repeated-measures ANOVA needs at least 2 levels of each factor");
  for (std::size_t s = 0; s < y.size(); ++s) {
    const std::string who = "subject index " + std::to_string(s);
    if (y[s].size() != a) throw std::invalid_argument(who + ": wrong number of levels of factor A");
    for (const auto& row : y[s]) {
      if (row.size() != b) throw std::invalid_argument(who + ": wrong number of levels of factor B");
      for (double v : row)
        if (!std::isfinite(v)) throw std::invalid_argument(who + ": a value is not finite");
    }
  }
}

// Error sums of squares this small relative to the data's total spread are rounding left over from an
// error term that is exactly zero in exact arithmetic.
constexpr double kZeroSsRel = 1e-12;

AnovaEffect make_effect(double ss, double ss_error, double df1, double df2, double ss_total) {
  AnovaEffect e{ss, ss_error, df1, df2, kNaN, kNaN, kNaN, ""};
  const double zero = kZeroSsRel * ss_total;
  const bool no_error = ss_error <= zero;
  const bool no_effect = ss <= zero;
  if (no_error && no_effect) {
    e.note = "the effect and its error term are both 0 (no variation): F and p are undefined";
    return e;
  }
  e.partial_eta2 = ss / (ss + ss_error);
  if (no_error) {
    e.F = kInf;
    e.p = 0.0;
    e.note = "the error term is 0 (the effect is the same in every subject): F is infinite";
    return e;
  }
  e.F = (ss / df1) / (ss_error / df2);
  e.p = f_survival(e.F, df1, df2);
  return e;
}

// The marginal means of every order: subject, A, B, A×B, subject×A, subject×B.
struct Margins {
  std::size_t n, a, b;
  double grand = 0;
  std::vector<double> s, A, B, AB, SA, SB;

  explicit Margins(const RmData& y)
      : n(y.size()), a(y[0].size()), b(y[0][0].size()), s(n), A(a), B(b), AB(a * b), SA(n * a), SB(n * b) {
    const double dn = static_cast<double>(n), da = static_cast<double>(a), db = static_cast<double>(b);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = 0; i < a; ++i)
        for (std::size_t j = 0; j < b; ++j) {
          const double v = y[k][i][j];
          grand += v / (dn * da * db);
          s[k] += v / (da * db);
          A[i] += v / (dn * db);
          B[j] += v / (dn * da);
          AB[i * b + j] += v / dn;
          SA[k * a + i] += v / db;
          SB[k * b + j] += v / da;
        }
  }
};

double sq(double v) { return v * v; }

// Each sum of squares from its own residuals (not from differences of raw totals), which keeps the
// small error terms accurate.
struct SumsOfSquares {
  double s = 0, a = 0, b = 0, ab = 0, axs = 0, bxs = 0, abxs = 0, total = 0;
};

SumsOfSquares sums_of_squares(const RmData& y, const Margins& m) {
  const double dn = static_cast<double>(m.n), da = static_cast<double>(m.a), db = static_cast<double>(m.b);
  SumsOfSquares ss;
  for (std::size_t i = 0; i < m.a; ++i) ss.a += dn * db * sq(m.A[i] - m.grand);
  for (std::size_t j = 0; j < m.b; ++j) ss.b += dn * da * sq(m.B[j] - m.grand);
  for (std::size_t i = 0; i < m.a; ++i)
    for (std::size_t j = 0; j < m.b; ++j) ss.ab += dn * sq(m.AB[i * m.b + j] - m.A[i] - m.B[j] + m.grand);
  for (std::size_t k = 0; k < m.n; ++k) {
    ss.s += da * db * sq(m.s[k] - m.grand);
    for (std::size_t i = 0; i < m.a; ++i) ss.axs += db * sq(m.SA[k * m.a + i] - m.A[i] - m.s[k] + m.grand);
    for (std::size_t j = 0; j < m.b; ++j) ss.bxs += da * sq(m.SB[k * m.b + j] - m.B[j] - m.s[k] + m.grand);
    for (std::size_t i = 0; i < m.a; ++i)
      for (std::size_t j = 0; j < m.b; ++j) {
        const double v = y[k][i][j];
        ss.abxs +=
            sq(v - m.AB[i * m.b + j] - m.SA[k * m.a + i] - m.SB[k * m.b + j] + m.A[i] + m.B[j] + m.s[k] - m.grand);
        ss.total += sq(v - m.grand);
      }
  }
  return ss;
}

}  // namespace

RmAnova2 rm_anova_2way(const RmData& y) {
  check_rm_data(y);
  const Margins m(y);
  const SumsOfSquares ss = sums_of_squares(y, m);
  const double df_s = static_cast<double>(m.n) - 1;
  const double df_a = static_cast<double>(m.a) - 1, df_b = static_cast<double>(m.b) - 1;
  RmAnova2 r{m.n, m.a, m.b, m.grand, ss.s, {}, {}, {}};
  r.a = make_effect(ss.a, ss.axs, df_a, df_a * df_s, ss.total);
  r.b = make_effect(ss.b, ss.bxs, df_b, df_b * df_s, ss.total);
  r.ab = make_effect(ss.ab, ss.abxs, df_a * df_b, df_a * df_b * df_s, ss.total);
  return r;
}

double f_survival(double F, double df1, double df2) {
  if (std::isnan(F)) return kNaN;
  if (F == kInf) return 0.0;
  if (F <= 0) return 1.0;
  if (!(df1 > 0) || !(df2 > 0)) throw std::invalid_argument("F distribution needs positive degrees of freedom");
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(df1, df2), F));
}

double arcsine_sqrt(double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("arcsine_sqrt: a proportion must lie in [0, 1]");
  return std::asin(std::sqrt(p));
}

double mean(std::span<const double> x) {
  if (x.empty()) return kNaN;
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double sample_sd(std::span<const double> x) {
  if (x.size() < 2) return kNaN;
  const double m = mean(x);
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

}  // namespace haptel::study
