#pragma once
// Test helper: wraps a problem and records which OpenMP threads evaluated it. Until two
// distinct threads have been seen, each evaluation waits (up to 2 s) for a second one, so that
// "at least 2 threads really ran" holds even on a loaded machine.
#include <omp.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>

#include "core/problem.hpp"

class ThreadRecorder final : public gaintune::Problem {
 public:
  explicit ThreadRecorder(const gaintune::Problem& p) : p_(p) {
    declare(gaintune::Capabilities{.residuals = p.residual_count()});
  }
  std::string name() const override { return p_.name(); }
  const gaintune::Bounds& bounds() const override { return p_.bounds(); }
  void evaluate_point(std::span<const double> x, const gaintune::PointRequest& request) const override {
    note_thread();
    p_.evaluate_point(x, request);
  }
  int distinct_threads() const { return distinct_.load(); }

 private:
  // Threads by system identity (OpenMP workers and std::threads alike).
  void note_thread() const {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      threads_.insert(std::this_thread::get_id());
      distinct_ = static_cast<int>(threads_.size());
    }
    if (omp_in_parallel()) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (distinct_.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    }
  }
  const gaintune::Problem& p_;
  mutable std::mutex mutex_;
  mutable std::set<std::thread::id> threads_;
  mutable std::atomic<int> distinct_{0};
};
