// The numerical routines of the study's analysis: Shapiro–Wilk's normality test (Royston's AS R94, the
// algorithm behind R's shapiro.test), a two-way repeated-measures ANOVA with both factors within
// subject, and the small helpers around them. The F and normal distributions come from Boost.Math.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace haptel::study {

// W and its p-value; both NaN, with `reason` saying why, when the test cannot be run on the data.
struct ShapiroWilk {
  double W;
  double p;
  std::string reason;  // empty when W and p were computed
  bool ok() const { return reason.empty(); }
};

// Royston's (1992, 1995) approximation of the Shapiro–Wilk weights a_1..a_n for a sample of n values
// (3 <= n <= 5000): antisymmetric (a_i = -a_{n+1-i}) with a unit sum of squares. Throws
// std::invalid_argument outside that range.
std::vector<double> shapiro_wilk_coefficients(std::size_t n);

// The Shapiro–Wilk test of x (any order) by AS R94: the p-value is exact for n = 3, Royston's normal
// approximation of a transform of W for 4 <= n <= 5000.
ShapiroWilk shapiro_wilk(std::span<const double> x);

// One effect of a repeated-measures ANOVA, tested against its own interaction with the subjects.
struct AnovaEffect {
  double ss;            // sum of squares of the effect
  double ss_error;      // sum of squares of the effect × subject interaction (the error term)
  double df1;           // degrees of freedom of the effect
  double df2;           // degrees of freedom of the error term
  double F;             // +inf when ss_error is 0 and ss is not; NaN when both are 0
  double p;             // P(F(df1, df2) > F); 0 for F = +inf, NaN for F = NaN
  double partial_eta2;  // ss / (ss + ss_error)
  std::string note;     // why F is infinite or undefined; empty otherwise
};

// Two-way repeated-measures ANOVA, both factors within subject.
struct RmAnova2 {
  std::size_t n_subjects;
  std::size_t levels_a;
  std::size_t levels_b;
  double grand_mean;
  double ss_subjects;
  AnovaEffect a;   // main effect of factor A
  AnovaEffect b;   // main effect of factor B
  AnovaEffect ab;  // the A×B interaction
};

// y[subject][i][j]: one value (a subject's mean over its trials) for level i of A and level j of B.
using RmData = std::vector<std::vector<std::vector<double>>>;

// Complete data only: at least 2 subjects, 2 levels of each factor, every subject with every cell and
// finite values; throws std::invalid_argument otherwise.
RmAnova2 rm_anova_2way(const RmData& y);

// P(X > F) for X ~ F(df1, df2): 0 for F = +inf, NaN for F = NaN; F < 0 gives 1.
double f_survival(double F, double df1, double df2);

// The variance-stabilising transform of a proportion p in [0, 1]: asin(sqrt(p)), in radians.
// Throws std::invalid_argument outside [0, 1].
double arcsine_sqrt(double p);

// Arithmetic mean; NaN for no values.
double mean(std::span<const double> x);

// Sample standard deviation (divisor n - 1); NaN for fewer than 2 values.
double sample_sd(std::span<const double> x);

}  // namespace haptel::study
