#include "optimizers/random_search.hpp"

#include "core/registry.hpp"

namespace gaintune {

const OptionTable<RandomSearchOptions>& RandomSearchOptions::table(const std::string&) {
  static const auto t = OptionTable<RandomSearchOptions>("optimizer random")
                            .integer("batch", &RandomSearchOptions::batch, 1, 1000000, "points per batch");
  return t;
}

RandomSearch::RandomSearch(RandomSearchOptions options, std::string name) : opt_(options), name_(std::move(name)) {
  RandomSearchOptions::table(name_).validate(opt_);
}

void RandomSearch::initialize(const Bounds& bounds, std::size_t, Rng& rng) {
  bounds_ = bounds;
  rng_ = &rng;
  first_ = true;
}

Eigen::MatrixXd RandomSearch::ask() {
  const auto d = static_cast<long>(bounds_.size());
  Eigen::MatrixXd X(d, opt_.batch);
  for (long i = 0; i < X.cols(); ++i)
    for (long k = 0; k < d; ++k) X(k, i) = rng_->uniform(bounds_.lower[k], bounds_.upper[k]);
  if (first_ && !start_point().empty()) X.col(0) = Eigen::Map<const Eigen::VectorXd>(start_point().data(), d);  // a warm start first
  first_ = false;
  return X;
}

namespace {
const OptimizerRegistrar registrar{
    make_entry<RandomSearch, RandomSearchOptions>("random", "uniform random search in the box (the floor)")};
}

}  // namespace gaintune
