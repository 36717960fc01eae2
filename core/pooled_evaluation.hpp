#pragma once
// Pooled evaluation: several runs of the same problem, executing concurrently, hand their
// evaluations to one EvaluationGate, which evaluates the pending points of all of them as one
// batch through the problem's evaluate_batch (for a closed-loop problem: SIMD lanes). This
// gives a sequential algorithm (NLopt's, one point per call) the batch path of the population
// methods, and merges small populations into large batches.
//
// A round starts when every run using the gate is waiting for its points (the last one to ask
// evaluates the round in its own thread), so the runs of a gate advance together, one request
// each per round. Each result depends on its point only (the problem's batch rule: result i in
// slot i, independent of the batch's composition and order), so a run's result is the same as
// when it evaluates alone, bit for bit; the tests check this.
//
// At most one thread of a gate's group computes at a time: the round and every evaluation that
// cannot be pooled (constrained points, residuals, batches with a deadline) hold the group's
// compute mutex. A group of gates sharing one mutex is one core's worth of work (the runner's
// cohorts, suites/runner.cpp); a round may use more threads where cores are idle
// (set_round_threads).
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "core/problem.hpp"

namespace gaintune {

class EvaluationGate {
 public:
  /// `problem` evaluates the rounds (an instance of the runs' problem, same spec); `compute`
  /// is the group's compute mutex.
  EvaluationGate(std::shared_ptr<const Problem> problem, std::mutex& compute);
  EvaluationGate(const EvaluationGate&) = delete;
  EvaluationGate& operator=(const EvaluationGate&) = delete;

  /// A run starts using the gate / is done with it. leave() runs the pending round if the
  /// leaving run was the only one not waiting.
  void join();
  void leave();

  /// The columns of X, evaluated in the next round: f[i], v[i] (v empty for an unconstrained
  /// problem), done[i] as Problem::evaluate_batch. Blocks until the round is done. An
  /// exception of one of these columns is rethrown here (the lowest column's), and only here.
  /// `caps` (empty: none) are the columns' exact caps (Problem::evaluate_capped): they travel
  /// with the columns into the round, whose other columns are uncapped (+inf), so a column's
  /// value is the one it would have alone.
  void evaluate(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> v,
                std::span<unsigned char> done, std::span<const double> caps = {});

  /// Threads a round may use (default 1): e.g. 1 + the cores other cohorts have left idle
  /// at the end of a suite. Results do not depend on it (Problem::evaluate_batch's rule).
  void set_round_threads(std::function<int()> threads);

  std::mutex& compute() const { return compute_; }
  const Problem& problem() const { return *problem_; }
  /// Rounds evaluated so far and the points in them (for tests and logs).
  std::size_t rounds() const;
  std::size_t points() const;

 private:
  struct Request {
    const Eigen::Ref<const Eigen::MatrixXd>* X;
    std::span<double> f, v;
    std::span<unsigned char> done;
    std::span<const double> caps;
    bool finished = false;
    std::exception_ptr error;
  };
  void run_round(std::unique_lock<std::mutex>& lock);

  std::shared_ptr<const Problem> problem_;
  std::mutex& compute_;
  mutable std::mutex mutex_;
  std::condition_variable finished_;
  std::size_t members_ = 0;
  std::vector<Request*> waiting_;
  std::size_t rounds_ = 0, points_ = 0;
  std::function<int()> round_threads_;
};

/// A run's view of a problem whose evaluations go through a gate: `own` (the run's instance)
/// answers everything else (bounds, names, reports, ...). Joins the gate on construction and
/// leaves it on destruction; destroy it as soon as the run is done, or the others wait for it.
class PooledProblem final : public ForwardingProblem {
 public:
  PooledProblem(const Problem& own, EvaluationGate& gate);
  ~PooledProblem() override;

  // Single-objective evaluations that want f only go through the gate (with their caps:
  // docs/optimizers.md, "Capping"); those a round cannot take (constraint values, fronts,
  // residuals, metrics, batches with a deadline) are the run's own problem's, holding the
  // group's compute mutex. Everything else is forwarded.
  void evaluate_point(std::span<const double> x, const PointRequest& request) const override;
  void evaluate_batch(const BatchRequest& request) const override;

 private:
  /// A request a round can take: the one objective wanted, nothing else.
  bool poolable(std::span<const double> f, std::span<const double> c, std::span<const double> r,
                std::span<const double> metrics) const;
  const Problem& own_;
  EvaluationGate& gate_;
};

}  // namespace gaintune
