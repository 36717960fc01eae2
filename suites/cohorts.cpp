#include "suites/cohorts.hpp"

#include <exception>
#include <thread>
#include <vector>

#include "core/registry.hpp"

namespace gaintune::suites {

std::unique_ptr<Problem> Cohort::pooled(const Problem& own) {
  EvaluationGate* gate = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& g = gates_[own.spec()];
    if (!g) {
      g = std::make_unique<EvaluationGate>(ProblemRegistry::global().make(own.spec()), compute_);
      g->set_round_threads([this] { return 1 + idle_.load(); });
    }
    gate = g.get();
  }
  return std::make_unique<PooledProblem>(own, *gate);
}

void run_in_cohorts(std::size_t n, int cohorts, int width, const std::function<void(std::size_t, Cohort&)>& run_one) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::size_t first_failure = n;
  std::exception_ptr error;
  std::atomic<int> idle{0};
  auto cohort_main = [&] {
    Cohort cohort(idle);
    std::atomic<int> active{width};
    std::vector<std::thread> members;
    for (int w = 0; w < width; ++w)
      members.emplace_back([&] {
        struct Leaving {  // the cohort's last member to find no run left idles its core
          std::atomic<int>& active;
          std::atomic<int>& idle;
          ~Leaving() {
            if (active.fetch_sub(1) == 1) idle.fetch_add(1);
          }
        } leaving{active, idle};
        while (!failed.load()) {
          const std::size_t i = next.fetch_add(1);
          if (i >= n) return;
          try {
            run_one(i, cohort);
          } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            failed = true;
            if (i < first_failure) first_failure = i, error = std::current_exception();
          }
        }
      });
    for (auto& t : members) t.join();
  };
  std::vector<std::thread> all;
  for (int c = 0; c < cohorts; ++c) all.emplace_back(cohort_main);
  for (auto& t : all) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace gaintune::suites
