#include "suites/ranks.hpp"

#include <cstdio>
#include <cstdlib>

#ifdef GAINTUNE_WITH_MPI
#include <mpi.h>
#endif

namespace gaintune::suites {

Ranks::Ranks() {
#ifdef GAINTUNE_WITH_MPI
  if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    active_ = true;
  }
#endif
}

Ranks::~Ranks() {
#ifdef GAINTUNE_WITH_MPI
  if (active_) MPI_Finalize();
#endif
}

void Ranks::barrier() const {
#ifdef GAINTUNE_WITH_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

int Ranks::broadcast(int v) const {
#ifdef GAINTUNE_WITH_MPI
  if (active_) MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return v;
}

void Ranks::abort(const std::string& message) const {
  std::fprintf(stderr, "gaintune: error: rank %d: %s\n", rank_, message.c_str());
#ifdef GAINTUNE_WITH_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
  std::exit(1);
}

}  // namespace gaintune::suites
