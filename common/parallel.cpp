// focusjet: optional MPI (see parallel.hpp).
#include "common/parallel.hpp"

#include <cstdlib>

#include "common/build_info.hpp"
#if FOCUSJET_HAVE_MPI
#include <mpi.h>
#endif

namespace fj::par {

namespace {
[[maybe_unused]] bool g_started = false;
}

void init(int* argc, char*** argv) {
#if FOCUSJET_HAVE_MPI
  const bool launched =
      std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  g_started = true;
#else
  (void)argc;
  (void)argv;
#endif
}

void finalize() {
#if FOCUSJET_HAVE_MPI
  if (g_started) MPI_Finalize();
  g_started = false;
#endif
}

int rank() {
#if FOCUSJET_HAVE_MPI
  if (g_started) {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
#endif
  return 0;
}

int size() {
#if FOCUSJET_HAVE_MPI
  if (g_started) {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
  }
#endif
  return 1;
}

void barrier() {
#if FOCUSJET_HAVE_MPI
  if (g_started) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

std::vector<long long> allreduce_sum(const std::vector<long long>& v) {
#if FOCUSJET_HAVE_MPI
  if (g_started) {
    std::vector<long long> out(v.size(), 0);
    MPI_Allreduce(v.data(), out.data(), static_cast<int>(v.size()), MPI_LONG_LONG, MPI_SUM,
                  MPI_COMM_WORLD);
    return out;
  }
#endif
  return v;
}

}  // namespace fj::par
