#pragma once
// Progress of a suite's stage on stderr (docs/experiments.md, "Progress").
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace gaintune::suites {

/// Progress on stderr: runs done / total, evaluations per second, ETA; at most once a second.
/// The runs report their evaluations while they run (pooled runs advance together and end in
/// bursts), and the ETA is the evaluation budget the unfinished runs have left over the rate so
/// far: an upper bound when runs stop early.
class SuiteProgress {
 public:
  SuiteProgress(std::string noun, std::size_t total, std::size_t skipped, std::uint64_t budget, bool quiet)
      : noun_(std::move(noun)), total_(total), done_(skipped), skipped_(skipped), budget_left_(budget), quiet_(quiet),
        start_(std::chrono::steady_clock::now()) {}
  /// `delta` more evaluations of a run that is still running.
  void evaluated(std::size_t delta) {
    std::lock_guard<std::mutex> lock(mutex_);
    evals_ += delta;
    print(false);
  }
  /// A run with `budget` is done after `evaluations`, `delta` of them not reported yet.
  void finished(std::uint64_t budget, std::size_t evaluations, std::size_t delta) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    evals_ += delta;
    finished_evals_ += evaluations;
    budget_left_ -= std::min<std::uint64_t>(budget, budget_left_);
    print(done_ == total_);
  }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  std::size_t evaluations() const { return evals_; }

 private:
  void print(bool last) {
    const double s = seconds();
    if (quiet_ || (!last && s - last_ < 1.0)) return;
    last_ = s;
    const double rate = s > 0 ? static_cast<double>(evals_) / s : 0.0;
    // Budget of the unfinished runs minus what they have used so far.
    const double running = static_cast<double>(evals_ - std::min(evals_, finished_evals_));
    const double outstanding = std::max(0.0, static_cast<double>(budget_left_) - running);
    const double eta = rate > 0 ? outstanding / rate : 0.0;
    std::fprintf(stderr, "run: %zu/%zu %s (%zu resumed), %.0f evaluations/s, %.1f s elapsed, ETA %.0f s\n", done_,
                 total_, noun_.c_str(), skipped_, rate, s, last ? 0.0 : eta);
  }

  std::mutex mutex_;
  std::string noun_;
  std::size_t total_, done_, skipped_, evals_ = 0, finished_evals_ = 0;
  std::uint64_t budget_left_;
  bool quiet_;
  double last_ = -1.0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gaintune::suites
