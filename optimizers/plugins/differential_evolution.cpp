// Example run-time plugin: differential evolution (DE/rand/1/bin, Storn & Price 1997).
// Built as a shared module (build/release/plugins/de.so); load it with
//     gaintune --plugin build/release/plugins/de.so tune --optimizer de ...
// It uses only the public core API: an options struct with an OptionTable, an AskTellOptimizer,
// and the C entry point of core/plugin.hpp. No core file knows about it.
#include <algorithm>

#include "core/plugin.hpp"
#include "core/registry.hpp"

namespace {

using namespace gaintune;

struct DeOptions {
  int population = 20;  // NP
  double F = 0.5;       // differential weight
  double CR = 0.9;      // crossover probability
  static const OptionTable<DeOptions>& table(const std::string&) {
    static const auto t = OptionTable<DeOptions>("optimizer de")
                              .integer("population", &DeOptions::population, 4, 100000, "population NP")
                              .real("F", &DeOptions::F, 0.0, 2.0, "differential weight")
                              .real("CR", &DeOptions::CR, 0.0, 1.0, "crossover probability");
    return t;
  }
};

class DifferentialEvolution final : public AskTellOptimizer {
 public:
  DifferentialEvolution(DeOptions o, std::string name) : opt_(o), name_(std::move(name)) { DeOptions::table(name_).validate(opt_); }
  std::string name() const override { return name_; }
  std::map<std::string, std::string> options() const override { return DeOptions::table(name_).to_strings(opt_); }
  // Population, trials and their values: about 4 NP x n doubles.
  double memory_estimate(const Problem& p, std::size_t) const override {
    return 8.0 * 4.0 * static_cast<double>(opt_.population) * static_cast<double>(p.dimension());
  }
  void initialize(const Bounds& b, std::size_t, Rng& rng) override {
    b_ = b;
    rng_ = &rng;
    X_.resize(0, 0);
  }
  Eigen::MatrixXd ask() override {
    const auto d = static_cast<long>(b_.size()), n = static_cast<long>(opt_.population);
    Eigen::MatrixXd T(d, n);
    if (X_.size() == 0) {
      for (long i = 0; i < n; ++i)
        for (long k = 0; k < d; ++k) T(k, i) = rng_->uniform(b_.lower[k], b_.upper[k]);
      if (!start_point().empty()) T.col(0) = Eigen::Map<const Eigen::VectorXd>(start_point().data(), d);  // a warm start
      return T;
    }
    for (long i = 0; i < n; ++i) {
      long r[3];
      for (int s = 0; s < 3; ++s) {
        do r[s] = static_cast<long>(rng_->below(static_cast<std::uint64_t>(n)));
        while (r[s] == i || (s > 0 && r[s] == r[0]) || (s > 1 && r[s] == r[1]));
      }
      const long jrand = static_cast<long>(rng_->below(static_cast<std::uint64_t>(d)));
      for (long k = 0; k < d; ++k) {
        const bool cross = rng_->uniform() < opt_.CR || k == jrand;
        const double v = cross ? X_(k, r[0]) + opt_.F * (X_(k, r[1]) - X_(k, r[2])) : X_(k, i);
        T(k, i) = std::clamp(v, b_.lower[k], b_.upper[k]);
      }
    }
    return T;
  }
  bool supports_constraints() const override { return true; }
  bool supports_start() const override { return true; }
  // Exact capping: a trial only has to beat its target's value (the first generation has none).
  std::vector<double> caps() const override {
    if (X_.size() == 0) return {};
    return F_;
  }
  void tell(const Eigen::MatrixXd& T, std::span<const double> f, std::span<const double> v) override {
    if (X_.size() == 0) {
      X_ = T;
      F_.assign(f.begin(), f.end());
      V_.assign(v.begin(), v.end());
      return;
    }
    // Greedy one-to-one selection: the trial replaces its target unless the target is better
    // by the feasibility rules (Deb), so ties go to the trial.
    for (long i = 0; i < T.cols(); ++i)
      if (!feasibility_better(F_[i], V_[i], f[i], v[i])) X_.col(i) = T.col(i), F_[i] = f[i], V_[i] = v[i];
  }

 private:
  DeOptions opt_;
  std::string name_;
  Bounds b_;
  Rng* rng_ = nullptr;
  Eigen::MatrixXd X_;
  std::vector<double> F_, V_;
};

void register_de(void* registry) {
  static_cast<OptimizerRegistry*>(registry)->add(
      make_entry<DifferentialEvolution, DeOptions>("de", "differential evolution DE/rand/1/bin (example plugin)"));
}

}  // namespace

extern "C" const gaintune_plugin_v1* gaintune_plugin_entry(void) {
  static const gaintune_plugin_v1 info{GAINTUNE_PLUGIN_ABI_VERSION, "de", "differential evolution (example plugin)",
                                       &register_de, nullptr};
  return &info;
}
