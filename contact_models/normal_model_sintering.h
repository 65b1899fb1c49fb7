// LIGGGHTS normal model `sintering`: Eq. (2a) of Wang & Chen (2012) through sintering_law.h.
//   pair_style gran model sintering tangential ... [implicitDashpot on|off] [stabilityCheck on|off]
//                                                  [maxOverlapChange X]
#ifndef NORMAL_MODEL_SINTERING_H
#define NORMAL_MODEL_SINTERING_H

#include "atom.h"
#include "contact_models.h"
#include "normal_model_base.h"
#include "sintering_liggghts.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels {

template <> class NormalModel<NORMAL_SINTERING> : public NormalModelBase {
public:
  NormalModel(LAMMPS *lmp, IContactHistorySetup *hsetup, ContactModelBase *cmb)
      : NormalModelBase(lmp, hsetup, cmb), state_(lmp), wall_(cmb->is_wall()) {}

  void registerSettings(Settings &settings) { state_.registerSettings(settings); }
  void postSettings(IContactHistorySetup *, ContactModelBase *) {}
  void connectToProperties(PropertyRegistry &) { state_.connect("model sintering", false); }
  double stressStrainExponent() { return 1.0; }

  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {
    if (!wall_ && state_.needsContactCounts())
      state_.contacts.count();
  }
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}

  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
    using namespace sintering;
    if (sidata.contact_flags)
      *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
    const Coefficients &c = state_.parameters.at(sidata.itype, sidata.jtype);
    const liggghts::ContactGeometry g =
        liggghts::contactGeometry(c, sidata.is_wall, sidata.radi, sidata.radj, sidata.deltan);
    const double dashpot = normalDashpot(c, g.neck_radius);
    const double dt = update->dt;
    const liggghts::ContactCounts &z = state_.contacts;
    const double mass = sidata.is_wall ? contactMass(sidata.mi, z.at(sidata.i) + 1, 1)
                                       : contactMass(sidata.meff, z.at(sidata.i), z.at(sidata.j));
    if (state_.unstable(dashpot, dt, mass))
      liggghts::reportUnstableDashpot(
          lmp, "normal", atom->tag[sidata.i], sidata.is_wall ? 0 : atom->tag[sidata.j], sidata.is_wall,
          dashpot, dt, mass, state_.parameters.massScaling(), g.neck_radius / g.equivalent_radius);

    // Eq. (2a) with dh/dt = -vn (vn > 0 separating), positive = repulsive along en = (xi - xj)/r.
    const double fn = (-dashpot * sidata.vn - sinteringForce(c, g.equivalent_radius, g.neck_radius)) *
                      state_.gain(dashpot, dt, mass);
    sidata.Fn = fn;

    // The overlap rate after this step's kick of the pair alone, dh/dt = -(vn + dt fn / meff).
    const double overlap_rate = -(sidata.vn + dt * fn / sidata.meff);
    const double ratio = overlapChangeRatio(overlap_rate, dt, sidata.deltan, g.equivalent_radius);
    if (state_.jumps(ratio))
      liggghts::reportOverlapJump(lmp, "sintering", atom->tag[sidata.i],
                                  sidata.is_wall ? 0 : atom->tag[sidata.j], sidata.is_wall, ratio,
                                  state_.max_overlap_change, sidata.deltan, g.equivalent_radius, dt);

    const double scale = sidata.is_wall ? sidata.area_ratio : 1.0;
    for (int k = 0; k < 3; ++k) {
      i_forces.delta_F[k] += scale * fn * sidata.en[k];
      j_forces.delta_F[k] -= fn * sidata.en[k];
    }
  }

private:
  sintering::liggghts::ModelState state_;
  bool wall_;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif
