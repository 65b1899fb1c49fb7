// liggghts-sinter: a drop-in for Debian's liggghts (same command line, all built-in styles) that
// also knows the sintering models registered in register_sintering.cpp.
#include <mpi.h>

#include "input.h"
#include "lammps.h"
#include "sintering_styles.h"

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);
  auto *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  sintering::liggghts::registerFixStyles(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
