// Several processes started by `mpirun -np N wavebuoy sweep ...` share one sweep: the library's
// SweepTransport over Open MPI (built with -DWAVEBUOY_WITH_MPI=ON). MPI is initialised only when
// the process was started by an MPI launcher, so a plain `wavebuoy` run never touches MPI.
#pragma once

#include "wavebuoy/study/sweep.hpp"

namespace wavebuoy::cli {

// The transport of this process, or nullptr when it runs alone (no launcher, or one rank).
// Throws ConfigError when started by an MPI launcher with several ranks but built without MPI.
SweepTransport* mpi_transport();
// This process's rank (0 when alone): only rank 0 prints and writes.
int mpi_rank();
// At the end of main(): MPI_Finalize if MPI was initialised.
void mpi_finalize();
// After an error on rank 0 of several: stops every rank with this exit code.
[[noreturn]] void mpi_abort(int code);
bool mpi_active();

}  // namespace wavebuoy::cli
