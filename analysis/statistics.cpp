#include "analysis/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "analysis/summary.hpp"
#include "core/rng.hpp"

namespace gaintune::analysis {
namespace {

const boost::math::normal_distribution<double> kStdNormal(0.0, 1.0);

double normal_sf(double z) { return boost::math::cdf(boost::math::complement(kStdNormal, z)); }
double normal_cdf(double z) { return boost::math::cdf(kStdNormal, z); }

/// The indices that sort `values` ascending (stable: ties keep their order).
std::vector<std::size_t> argsort(std::span<const double> values) {
  std::vector<std::size_t> idx(values.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  return idx;
}

/// The standard error of a difference of two mean ranks after Friedman: sqrt(k (k + 1) / (6 N)).
double mean_rank_se(int k, std::size_t n_blocks) {
  const double kk = k;
  return std::sqrt(kk * (kk + 1.0) / (6.0 * static_cast<double>(n_blocks)));
}

/// Σ (t³ − t) over the groups of tied values.
double tie_term(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  double s = 0.0;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j < v.size() && v[j] == v[i]) ++j;
    const double t = static_cast<double>(j - i);
    s += t * t * t - t;
    i = j;
  }
  return s;
}

/// Frequencies of U = 0 .. n1 n2 under the null (no ties): the coefficients of the Gaussian
/// binomial [n1 + n2 choose n1]_q, built as prod_i (1 - q^(n2 + i)) / (1 - q^i).
std::vector<double> mwu_frequencies(std::size_t n1, std::size_t n2) {
  std::vector<double> c(n1 * n2 + n1 + 1, 0.0);
  c[0] = 1.0;
  std::size_t degree = 0;
  for (std::size_t i = 1; i <= n1; ++i) {
    const std::size_t shift = n2 + i;
    for (std::size_t j = degree + shift; j >= shift; --j) c[j] -= c[j - shift];  // times (1 - q^shift)
    degree += shift;
    for (std::size_t j = i; j <= degree; ++j) c[j] += c[j - i];  // divided by (1 - q^i)
    degree -= i;
  }
  c.resize(n1 * n2 + 1);
  return c;
}

/// Frequencies of T+ = 0 .. n (n + 1) / 2 under the null: coefficients of prod_i (1 + q^i).
std::vector<double> wilcoxon_frequencies(std::size_t n) {
  const std::size_t max = n * (n + 1) / 2;
  std::vector<double> c(max + 1, 0.0);
  c[0] = 1.0;
  std::size_t degree = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = degree + i; j >= i; --j) c[j] += c[j - i];
    degree += i;
  }
  return c;
}

}  // namespace

std::vector<double> rank_average(std::span<const double> values) {
  const std::size_t n = values.size();
  if (std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); }))
    throw std::invalid_argument("rank_average: NaN has no rank");
  const auto idx = argsort(values);
  std::vector<double> ranks(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && values[idx[j]] == values[idx[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + 1 + j);  // mean of positions i+1 .. j
    for (std::size_t k = i; k < j; ++k) ranks[idx[k]] = r;
    i = j;
  }
  return ranks;
}

TestResult mann_whitney_u(std::span<const double> x, std::span<const double> y, Alternative alternative,
                          PMethod method, bool continuity) {
  const std::size_t n1 = x.size(), n2 = y.size();
  if (n1 == 0 || n2 == 0) throw std::invalid_argument("mann_whitney_u: both samples must be non-empty");
  std::vector<double> all(x.begin(), x.end());
  all.insert(all.end(), y.begin(), y.end());
  const auto ranks = rank_average(all);
  const double r1 = std::accumulate(ranks.begin(), ranks.begin() + static_cast<long>(n1), 0.0);
  const double u1 = r1 - static_cast<double>(n1) * static_cast<double>(n1 + 1) / 2.0;
  const double nn = static_cast<double>(n1) * static_cast<double>(n2);
  const double u2 = nn - u1;
  const double ties = tie_term(all);
  if (method == PMethod::auto_select) method = (n1 > 8 && n2 > 8) || ties > 0.0 ? PMethod::asymptotic : PMethod::exact;
  if (method == PMethod::exact && ties > 0.0) throw std::invalid_argument("mann_whitney_u: no exact test with ties");
  // scipy: greater uses U1, less U2, two-sided max(U1, U2) doubled.
  const double u = alternative == Alternative::greater ? u1 : alternative == Alternative::less ? u2 : std::max(u1, u2);
  const double factor = alternative == Alternative::two_sided ? 2.0 : 1.0;
  double p = 0.0;
  if (method == PMethod::exact) {
    const auto freq = mwu_frequencies(n1, n2);
    const double total = std::accumulate(freq.begin(), freq.end(), 0.0);
    double tail = 0.0;  // P(U >= u)
    for (std::size_t k = static_cast<std::size_t>(std::llround(u)); k < freq.size(); ++k) tail += freq[k];
    p = tail / total;
  } else {
    const double n = static_cast<double>(n1 + n2);
    const double sigma = std::sqrt(nn / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0))));
    const double z = (u - nn / 2.0 - (continuity ? 0.5 : 0.0)) / sigma;
    p = normal_sf(z);
  }
  return {u1, std::clamp(p * factor, 0.0, 1.0), method == PMethod::exact};
}

TestResult wilcoxon_signed_rank(std::span<const double> d_in, Alternative alternative, PMethod method,
                                ZeroMethod zero_method, bool continuity) {
  std::vector<double> d(d_in.begin(), d_in.end());
  const auto n_zero = static_cast<std::size_t>(std::count(d.begin(), d.end(), 0.0));
  if (zero_method == ZeroMethod::wilcox) d.erase(std::remove(d.begin(), d.end(), 0.0), d.end());
  const std::size_t count = d.size();
  if (count == 0) throw std::invalid_argument("wilcoxon_signed_rank: no non-zero differences");
  std::vector<double> absd(count);
  for (std::size_t i = 0; i < count; ++i) absd[i] = std::abs(d[i]);
  const auto r = rank_average(absd);
  double r_plus = 0.0, r_minus = 0.0, r_zero = 0.0;
  for (std::size_t i = 0; i < count; ++i) (d[i] > 0 ? r_plus : d[i] < 0 ? r_minus : r_zero) += r[i];
  if (zero_method == ZeroMethod::zsplit) r_plus += r_zero / 2.0, r_minus += r_zero / 2.0;
  const double t = alternative == Alternative::two_sided ? std::min(r_plus, r_minus) : r_plus;
  const bool zeros_left = zero_method != ZeroMethod::wilcox && n_zero > 0;
  const bool ties = tie_term(absd) > 0.0;
  if (method == PMethod::auto_select) method = count <= 50 && !zeros_left && !ties ? PMethod::exact : PMethod::asymptotic;
  if (method == PMethod::exact && (zeros_left || ties))
    throw std::invalid_argument("wilcoxon_signed_rank: no exact test with zeros or ties");
  const double nc = static_cast<double>(count);
  double p = 0.0;
  if (method == PMethod::exact) {
    const auto freq = wilcoxon_frequencies(count);
    const double total = std::ldexp(1.0, static_cast<int>(count));
    const auto rp = static_cast<std::size_t>(std::llround(r_plus));
    auto sum = [&](std::size_t lo, std::size_t hi) {  // P(lo <= T+ <= hi)
      double s = 0.0;
      for (std::size_t k = lo; k <= hi && k < freq.size(); ++k) s += freq[k];
      return s / total;
    };
    const std::size_t top = freq.size() - 1;
    if (alternative == Alternative::two_sided) {
      p = rp == top / 2 && top % 2 == 0 ? 1.0 : 2.0 * std::min(sum(0, rp), sum(rp, top));
    } else if (alternative == Alternative::greater) {
      p = sum(rp, top);
    } else {
      p = sum(0, rp);
    }
  } else {
    double mn = nc * (nc + 1.0) * 0.25;
    double se = nc * (nc + 1.0) * (2.0 * nc + 1.0);
    std::vector<double> ranked = r;
    if (zero_method == ZeroMethod::pratt) {
      ranked.clear();
      for (std::size_t i = 0; i < count; ++i)
        if (d[i] != 0.0) ranked.push_back(r[i]);
      const double z0 = static_cast<double>(n_zero);
      mn -= z0 * (z0 + 1.0) * 0.25;
      se -= z0 * (z0 + 1.0) * (2.0 * z0 + 1.0);
    }
    se -= 0.5 * tie_term(ranked);
    se = std::sqrt(se / 24.0);
    double c = 0.0;
    if (continuity) c = alternative == Alternative::two_sided ? 0.5 * (t > mn ? 1.0 : t < mn ? -1.0 : 0.0)
                        : alternative == Alternative::less    ? -0.5
                                                              : 0.5;
    const double z = (t - mn - c) / se;
    p = alternative == Alternative::two_sided ? 2.0 * normal_sf(std::abs(z))
        : alternative == Alternative::greater ? normal_sf(z)
                                              : normal_cdf(z);
  }
  return {t, std::clamp(p, 0.0, 1.0), method == PMethod::exact};
}

FriedmanResult friedman(const std::vector<std::vector<double>>& table) {
  FriedmanResult out;
  out.blocks = table.size();
  if (out.blocks < 2) throw std::invalid_argument("friedman: needs at least 2 blocks");
  out.algorithms = table.front().size();
  const std::size_t k = out.algorithms;
  if (k < 2) throw std::invalid_argument("friedman: needs at least 2 algorithms");
  std::vector<double> rank_sum(k, 0.0);
  double ties = 0.0;
  for (const auto& row : table) {
    if (row.size() != k) throw std::invalid_argument("friedman: every block needs one value per algorithm");
    const auto r = rank_average(row);
    for (std::size_t j = 0; j < k; ++j) rank_sum[j] += r[j];
    ties += tie_term(row);
  }
  const double n = static_cast<double>(out.blocks), kk = static_cast<double>(k);
  double ssbn = 0.0;
  for (double s : rank_sum) ssbn += s * s;
  const double chi2 = 12.0 / (kk * n * (kk + 1.0)) * ssbn - 3.0 * n * (kk + 1.0);
  const double correction = 1.0 - ties / (kk * (kk * kk - 1.0) * n);
  // Every block ties every algorithm: the tie-corrected statistic is 0/0 (scipy gives nan).
  if (!(correction > 0.0)) throw std::invalid_argument("friedman: every block ties all algorithms (no ranking information)");
  out.chi2 = chi2 / correction;
  out.chi2_uncorrected = chi2;
  boost::math::chi_squared_distribution<double> chi(kk - 1.0);
  out.pvalue = boost::math::cdf(boost::math::complement(chi, out.chi2));
  for (double s : rank_sum) out.mean_ranks.push_back(s / n);
  out.df1 = kk - 1.0;
  out.df2 = (kk - 1.0) * (n - 1.0);
  const double denom = n * (kk - 1.0) - chi2;
  out.iman_davenport_f = denom > 0.0 ? (n - 1.0) * chi2 / denom : std::numeric_limits<double>::infinity();
  if (std::isfinite(out.iman_davenport_f)) {
    boost::math::fisher_f_distribution<double> f(out.df1, out.df2);
    out.f_pvalue = boost::math::cdf(boost::math::complement(f, out.iman_davenport_f));
  } else {
    out.f_pvalue = 0.0;
  }
  return out;
}

double studentized_range_quantile_inf(double p, int k) {
  if (k < 2) throw std::invalid_argument("studentized range: k must be >= 2");
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("studentized range: p must lie in (0, 1)");
  auto cdf = [k](double q) {
    auto integrand = [k, q](double z) {
      // Φ(z) − Φ(z − q), from the upper tails where they are small (no cancellation).
      const double inside = z > 0.0 ? normal_sf(z - q) - normal_sf(z) : normal_cdf(z) - normal_cdf(z - q);
      return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI) * std::pow(inside, k - 1);
    };
    double error = 0.0;
    const double v =
        boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, -12.0, 12.0 + q, 15, 1e-15, &error);
    return k * v;
  };
  boost::uintmax_t iterations = 200;
  const auto root = boost::math::tools::toms748_solve([&](double q) { return cdf(q) - p; }, 1e-6, 40.0,
                                                      boost::math::tools::eps_tolerance<double>(52), iterations);
  return 0.5 * (root.first + root.second);
}

double nemenyi_q(double alpha, int k) { return studentized_range_quantile_inf(1.0 - alpha, k) / std::sqrt(2.0); }

double nemenyi_cd(double alpha, int k, std::size_t n_blocks) { return nemenyi_q(alpha, k) * mean_rank_se(k, n_blocks); }

std::vector<double> holm_adjust(std::span<const double> p) {
  const std::size_t m = p.size();
  const auto idx = argsort(p);
  std::vector<double> adj(m);
  double running = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - j) * p[idx[j]]));
    adj[idx[j]] = running;
  }
  return adj;
}

TestResult friedman_posthoc(double rank_i, double rank_j, int k, std::size_t n_blocks) {
  const double z = (rank_i - rank_j) / mean_rank_se(k, n_blocks);
  return {z, std::clamp(2.0 * normal_sf(std::abs(z)), 0.0, 1.0), false};
}

double vargha_delaney_a12(std::span<const double> x, std::span<const double> y) {
  const auto r = mann_whitney_u(x, y, Alternative::two_sided, PMethod::asymptotic);
  return r.statistic / (static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

std::string a12_magnitude(double a12) {
  const double d = std::abs(a12 - 0.5);
  if (d < 0.06) return "negligible";
  if (d < 0.14) return "small";
  if (d < 0.21) return "medium";
  return "large";
}

Interval bootstrap_median_interval(std::span<const double> values, std::uint64_t seed, double level,
                                   std::size_t resamples) {
  if (values.empty()) throw std::invalid_argument("bootstrap: no values");
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("bootstrap: level must lie in (0, 1)");
  Rng rng(seed);
  std::vector<double> medians(resamples), sample(values.size());
  for (std::size_t b = 0; b < resamples; ++b) {
    for (auto& s : sample) s = values[rng.below(values.size())];
    medians[b] = median(sample);
  }
  return {quantile(medians, (1.0 - level) / 2.0), quantile(medians, (1.0 + level) / 2.0)};
}

}  // namespace gaintune::analysis
