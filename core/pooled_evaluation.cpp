#include "core/pooled_evaluation.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace gaintune {

EvaluationGate::EvaluationGate(std::shared_ptr<const Problem> problem, std::mutex& compute)
    : problem_(std::move(problem)), compute_(compute) {
  if (!problem_) throw std::logic_error("EvaluationGate: no problem");
}

void EvaluationGate::set_round_threads(std::function<int()> threads) {
  std::lock_guard<std::mutex> lock(mutex_);
  round_threads_ = std::move(threads);
}

void EvaluationGate::join() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++members_;
}

void EvaluationGate::leave() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (members_ == 0) throw std::logic_error("EvaluationGate::leave without join");
  --members_;
  // The others may all be waiting for this run to ask: then it must start their round.
  if (members_ > 0 && waiting_.size() >= members_) run_round(lock);
}

std::size_t EvaluationGate::rounds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rounds_;
}

std::size_t EvaluationGate::points() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return points_;
}

void EvaluationGate::evaluate(const Eigen::Ref<const Eigen::MatrixXd>& X, std::span<double> f, std::span<double> v,
                              std::span<unsigned char> done, std::span<const double> caps) {
  const auto n = static_cast<std::size_t>(X.cols());
  if (f.size() < n || done.size() < n || (!v.empty() && v.size() < n) || (!caps.empty() && caps.size() < n))
    throw std::logic_error("EvaluationGate::evaluate: result span smaller than the batch");
  if (static_cast<std::size_t>(X.rows()) != problem_->dimension())
    throw std::logic_error("EvaluationGate::evaluate: points of the wrong dimension");
  Request request{&X, f.first(n), v.empty() ? v : v.first(n), done.first(n), caps.empty() ? caps : caps.first(n), false, nullptr};
  std::unique_lock<std::mutex> lock(mutex_);
  if (members_ == 0) throw std::logic_error("EvaluationGate::evaluate without join");
  waiting_.push_back(&request);
  if (waiting_.size() >= members_) run_round(lock);
  finished_.wait(lock, [&] { return request.finished; });
  lock.unlock();
  if (request.error) std::rethrow_exception(request.error);
}

// Called with the lock held by the run whose request completed the round (or that left);
// returns with it held, every request of the round finished.
void EvaluationGate::run_round(std::unique_lock<std::mutex>& lock) {
  std::vector<Request*> round;
  round.swap(waiting_);
  lock.unlock();
  std::size_t n = 0;
  for (const Request* r : round) n += static_cast<std::size_t>(r->X->cols());
  const bool constrained = problem_->constraint_count() > 0;
  Eigen::MatrixXd all(static_cast<long>(problem_->dimension()), static_cast<long>(n));
  for (std::size_t c = 0; const Request* r : round) {
    all.middleCols(static_cast<long>(c), r->X->cols()) = *r->X;
    c += static_cast<std::size_t>(r->X->cols());
  }
  std::vector<double> f(n), v(constrained ? n : 0);
  std::vector<unsigned char> done(n, 0);
  // The round's caps: each capped request's own, +inf (no cap) for the others' columns.
  std::vector<double> caps;
  if (std::any_of(round.begin(), round.end(), [](const Request* r) { return !r->caps.empty(); })) {
    caps.reserve(n);
    for (const Request* r : round)
      if (r->caps.empty()) caps.insert(caps.end(), static_cast<std::size_t>(r->X->cols()), std::numeric_limits<double>::infinity());
      else caps.insert(caps.end(), r->caps.begin(), r->caps.end());
  }
  bool whole_failed = false;
  const int threads = round_threads_ ? std::max(1, round_threads_()) : 1;
  {
    std::lock_guard<std::mutex> busy(compute_);
    std::exception_ptr whole_error;
    try {
      problem_->evaluate_costs(all, f, v, done, {threads, std::nullopt, caps});
    } catch (...) {
      whole_failed = true;
      whole_error = std::current_exception();
    }
    if (whole_failed) {
      // Each request alone, so that each run gets the exception its own columns raise, as
      // if it had evaluated by itself (rare: an evaluation that throws is a problem's bug).
      for (Request* r : round) {
        try {
          std::vector<double> rv(constrained ? r->f.size() : 0);
          problem_->evaluate_costs(*r->X, r->f, constrained ? std::span<double>(rv) : std::span<double>(), r->done,
                                   {1, std::nullopt, r->caps});
          if (!r->v.empty()) std::copy(rv.begin(), rv.end(), r->v.begin());
        } catch (...) {
          r->error = std::current_exception();
        }
      }
      // None failed alone: the problem is not a function of x (a Python fitness that raised once,
      // a counter): the round's exception is every request's, never swallowed by the retry, so
      // the outcome does not depend on the pool.
      if (std::none_of(round.begin(), round.end(), [](const Request* r) { return static_cast<bool>(r->error); }))
        for (Request* r : round) r->error = whole_error;
    }
  }
  if (!whole_failed) {
    for (std::size_t c = 0; Request* r : round) {
      for (std::size_t i = 0; i < r->f.size(); ++i, ++c) {
        r->f[i] = f[c];
        r->done[i] = done[c];
        if (!r->v.empty()) r->v[i] = constrained ? v[c] : 0.0;
      }
    }
  }
  lock.lock();
  ++rounds_;
  points_ += n;
  for (Request* r : round) r->finished = true;
  finished_.notify_all();
}

PooledProblem::PooledProblem(const Problem& own, EvaluationGate& gate) : ForwardingProblem(own), own_(own), gate_(gate) {
  if (own.dimension() != gate.problem().dimension() || own.spec() != gate.problem().spec())
    throw std::logic_error("PooledProblem: the gate evaluates another problem (" + gate.problem().spec() + ")");
  gate_.join();
}

PooledProblem::~PooledProblem() { gate_.leave(); }

bool PooledProblem::poolable(std::span<const double> f, std::span<const double> c, std::span<const double> r,
                             std::span<const double> metrics) const {
  return objective_count() == 1 && !f.empty() && c.empty() && r.empty() && metrics.empty();
}

void PooledProblem::evaluate_point(std::span<const double> x, const PointRequest& request) const {
  if (!poolable(request.f, request.c, request.r, request.metrics)) {
    std::lock_guard<std::mutex> busy(gate_.compute());
    own_.evaluate_point(x, request);
    return;
  }
  const Eigen::Map<const Eigen::MatrixXd> X(x.data(), static_cast<long>(x.size()), 1);
  unsigned char done = 0;
  const bool capped = request.cap < std::numeric_limits<double>::infinity();
  gate_.evaluate(X, request.f.first(1), {}, std::span<unsigned char>(&done, 1),
                 capped ? std::span<const double>(&request.cap, 1) : std::span<const double>());
}

void PooledProblem::evaluate_batch(const BatchRequest& request) const {
  if (request.control.deadline || !poolable(request.f, request.c, request.r, request.metrics)) {
    std::lock_guard<std::mutex> busy(gate_.compute());  // a round has no deadline: evaluate alone
    own_.evaluate_batch(request);
    return;
  }
  gate_.evaluate(request.X, request.f, request.violation, request.done, request.control.caps);
}

}  // namespace gaintune
