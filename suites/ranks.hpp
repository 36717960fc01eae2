#pragma once
// The processes of a suite: MPI ranks when launched by mpirun, one process otherwise
// (docs/experiments.md, "MPI").
#include <string>

namespace gaintune::suites {

/// MPI when launched by mpirun (OpenMPI's or a PMI environment), a single process otherwise.
/// Runs are handed out by claiming their directories (flock), not by fixed shards: whichever
/// rank or thread is free takes the next unclaimed run, on one machine or on several sharing
/// the output directory.
class Ranks {
 public:
  Ranks();
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  void barrier() const;
  /// Rank 0's value on every rank.
  int broadcast(int v) const;
  /// Prints the message and ends every rank (exit status 1).
  [[noreturn]] void abort(const std::string& message) const;

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

}  // namespace gaintune::suites
