// Adds the sintering fix styles (sinter/implicit, sinter/adapt) to a LAMMPS instance's fix table.
// The contact models register themselves from a static initialiser; LIGGGHTS has no such hook for
// fixes, so the table is filled when a sintering pair or wall style is created (and, in
// liggghts-sinter, right after start-up). Scripts define these fixes after pair_style gran model sintering.
#ifndef SINTERING_STYLES_H
#define SINTERING_STYLES_H

namespace LAMMPS_NS {
class LAMMPS;
}

namespace sintering {
namespace liggghts {
void registerFixStyles(LAMMPS_NS::LAMMPS *lmp);
}
} // namespace sintering

#endif
