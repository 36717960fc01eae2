#pragma once
// Statistical comparison of optimizers across seeds and problems (Demšar 2006; Vargha & Delaney
// 2000; Hansen et al., COCO performance assessment, arXiv:1605.03560). The formulas follow
// scipy 1.10.1 exactly where scipy has the test, and are checked against its outputs
// (tests/data/stats_reference_values.json, to 1e-12 relative). Distributions come from
// Boost.Math; exact null distributions are counted, never approximated.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gaintune::analysis {

enum class Alternative { two_sided, less, greater };
/// auto_select: exact when allowed and small (see each test), otherwise asymptotic.
enum class PMethod { auto_select, exact, asymptotic };

struct TestResult {
  double statistic = 0.0;
  double pvalue = 1.0;
  bool exact = false;  // which method produced the p-value
};

/// Mid-ranks (1-based; ties get the mean of their positions), as scipy.stats.rankdata.
std::vector<double> rank_average(std::span<const double> values);

/// Two-sided, less or greater Mann–Whitney U test of x against y (unpaired). statistic = U1 =
/// R1 - n1 (n1 + 1) / 2 (mid-ranks). Exact null by counting (no ties only); normal
/// approximation with tie correction and optional continuity correction otherwise.
/// auto_select: exact if there are no ties and n1 <= 8 or n2 <= 8 (scipy's rule).
TestResult mann_whitney_u(std::span<const double> x, std::span<const double> y,
                          Alternative alternative = Alternative::two_sided, PMethod method = PMethod::auto_select,
                          bool continuity = true);

enum class ZeroMethod { wilcox, pratt, zsplit };
/// Wilcoxon signed-rank test of paired differences d = x - y. statistic: min(T+, T-) for
/// two-sided, T+ otherwise (scipy). zero_method: wilcox drops zero differences first; pratt
/// ranks them, then drops them; zsplit gives half of their ranks to each side. Exact null by
/// counting (no zeros, no ties); normal approximation with tie correction otherwise.
/// auto_select: exact if n <= 50 and there are no zeros or ties.
TestResult wilcoxon_signed_rank(std::span<const double> d, Alternative alternative = Alternative::two_sided,
                                PMethod method = PMethod::auto_select, ZeroMethod zero_method = ZeroMethod::wilcox,
                                bool continuity = false);

/// Friedman test on an N x k table (N blocks: problems or seeds; k algorithms; smaller is
/// better, rank 1 = best). chi2 is scipy's (divided by the tie correction); Iman–Davenport's
/// F uses the uncorrected statistic, as Demšar 2006 (eq. 4-5).
struct FriedmanResult {
  std::size_t blocks = 0, algorithms = 0;
  std::vector<double> mean_ranks;
  double chi2 = 0.0, pvalue = 1.0;  // tie-corrected, chi-square with k - 1 df
  double chi2_uncorrected = 0.0;
  double iman_davenport_f = 0.0, f_pvalue = 1.0;  // F(k - 1, (k - 1)(N - 1))
  double df1 = 0.0, df2 = 0.0;
};
/// std::invalid_argument for fewer than 2 blocks or algorithms, or when every block ties all
/// algorithms (the tie-corrected statistic is 0/0 then).
FriedmanResult friedman(const std::vector<std::vector<double>>& table);

/// Quantile of the studentized range with infinite degrees of freedom (the range of k standard
/// normal samples): P(range <= q) = k ∫ φ(z) [Φ(z) − Φ(z − q)]^(k−1) dz, integrated with
/// Boost's Gauss–Kronrod quadrature and inverted with TOMS 748.
double studentized_range_quantile_inf(double p, int k);
/// Nemenyi's q_alpha = studentized_range_quantile_inf(1 - alpha, k) / sqrt(2) (Demšar, Table 5).
double nemenyi_q(double alpha, int k);
/// Critical difference of mean ranks: q_alpha sqrt(k (k + 1) / (6 N)).
double nemenyi_cd(double alpha, int k, std::size_t n_blocks);

/// Holm's step-down adjustment: sort ascending, adj_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)),
/// returned in the input order.
std::vector<double> holm_adjust(std::span<const double> p);

/// Post-hoc z test of two mean ranks after Friedman: z = (R_i − R_j) / sqrt(k (k + 1) / (6 N)),
/// two-sided p = 2 Φ(−|z|).
TestResult friedman_posthoc(double rank_i, double rank_j, int k, std::size_t n_blocks);

/// Vargha–Delaney A12 = P(X > Y) + P(X = Y) / 2 = U1 / (n1 n2). For costs (smaller is better),
/// the probability that X beats Y is 1 − A12(X, Y).
double vargha_delaney_a12(std::span<const double> x, std::span<const double> y);
/// "negligible" (|A − 0.5| < 0.06), "small" (< 0.14), "medium" (< 0.21), "large".
std::string a12_magnitude(double a12);

/// Seeded percentile bootstrap interval of the median: `resamples` resamples with replacement,
/// the (1 - level)/2 and (1 + level)/2 type-7 quantiles of their medians.
struct Interval {
  double low = 0.0, high = 0.0;
};
Interval bootstrap_median_interval(std::span<const double> values, std::uint64_t seed, double level = 0.95,
                                   std::size_t resamples = 2000);

}  // namespace gaintune::analysis
