// MPI_Abort through MPI's profiling interface, flushing every C stream first. LIGGGHTS stops a rank with
// error->one() (a missing input script, a bad random seed, ...) by writing the message to the screen
// and the log file and calling MPI_Abort, which ends the process without flushing them: with standard
// output or the log on a file, the message was lost. Linked into liggghts-sinter and the LD_PRELOAD
// plugin, this definition comes before Open MPI's for LIGGGHTS' calls.
#include <mpi.h>

#include <cstdio>

extern "C" __attribute__((visibility("default"))) int MPI_Abort(MPI_Comm comm, int errorcode) {
  std::fflush(nullptr);
  return PMPI_Abort(comm, errorcode);
}
