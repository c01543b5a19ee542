// focusjet: optional MPI for distributing independent runs (sweeps, comparison studies) over
// ranks. Every function is a no-op (one rank) when focusjet is built without MPI
// (FOCUSJET_WITH_MPI=OFF) or not launched by mpirun; within a run, parallelism is OpenMP.
#pragma once

#include <vector>

namespace fj::par {

/// Initialises MPI when the build has it and the process was started by an MPI launcher
/// (OpenMPI's OMPI_COMM_WORLD_SIZE or a PMI_SIZE in the environment); otherwise does nothing.
/// Call once from main, before any thread is started.
void init(int* argc, char*** argv);
/// Finalises MPI if init started it.
void finalize();
int rank();  ///< 0 without MPI
int size();  ///< 1 without MPI
void barrier();
/// Element-wise sum of `v` over all ranks, returned on every rank.
std::vector<long long> allreduce_sum(const std::vector<long long>& v);

}  // namespace fj::par
