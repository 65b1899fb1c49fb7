// LIGGGHTS normal model `sintering`: Eq. (2a) of Wang & Chen (2012) through sintering_law.h.
//   pair_style gran model sintering tangential ... [implicitDashpot on|off] [stabilityCheck on|off]
//                                                  [maxOverlapChange X]
#ifndef NORMAL_MODEL_SINTERING_H
#define NORMAL_MODEL_SINTERING_H

#include "atom.h"
#include "contact_models.h"
#include "fix_wall_gran.h"
#include "normal_model_base.h"
#include "pair_gran.h"
#include "sintering_liggghts.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels {

template <> class NormalModel<NORMAL_SINTERING> : public NormalModelBase {
public:
  NormalModel(LAMMPS *lmp, IContactHistorySetup *hsetup, ContactModelBase *cmb)
      : NormalModelBase(lmp, hsetup, cmb), state_(lmp), owner_(hsetup), wall_(cmb->is_wall()) {}

  void registerSettings(Settings &settings) { state_.registerSettings(settings); }
  void postSettings(IContactHistorySetup *, ContactModelBase *) {}
  void connectToProperties(PropertyRegistry &) {
    tangential_ = tangentialIsSintering();
    state_.connect("model sintering", tangential_);
  }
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
    // LIGGGHTS does not check a mesh's type against the atom types (a primitive wall's it does): its
    // properties had been read from beyond the per-type-pair tables.
    if (wall_ && (sidata.jtype < 1 || sidata.jtype > atom->ntypes))
      liggghts::reportWallType(lmp, sidata.i, sidata.jtype);
    const Coefficients &c = state_.parameters.at(sidata.itype, sidata.jtype);
    liggghts::requireOverlapWithinLaw(lmp, "sintering", sidata.i, sidata.is_wall ? -1 : sidata.j,
                                      sidata.deltan, sidata.radi, sidata.radj);
    const liggghts::ContactGeometry g =
        liggghts::contactGeometry(c, sidata.is_wall, sidata.radi, sidata.radj, sidata.deltan);
    const double dashpot = normalDashpot(c, g.neck_radius_squared);
    // The dashpots of Eqs. (2a) and (2b) of this contact, for the tangential model that runs next
    // (eta = 0 without `tangential sintering`).
    sidata.gamman = dashpot;
    sidata.gammat = tangentialDashpot(c, g.equivalent_radius, g.neck_radius_squared);

    const double dt = update->dt;
    const double pair_mobility = 1.0 / sidata.meff; // a wall's meff is the sphere's mass
    const double mobility = state_.contacts.mobility(pair_mobility, sidata.i, sidata.j, sidata.is_wall);
    if (state_.unstable(dashpot, dt, mobility))
      liggghts::reportUnstableDashpot(
          lmp, "normal", atom->tag[sidata.i], sidata.is_wall ? 0 : atom->tag[sidata.j], sidata.is_wall,
          dashpot, dt, mobility, state_.parameters.massScaling(), g.neck_radius / g.equivalent_radius);

    // Eq. (2a) with dh/dt = -vn (vn > 0 separating), positive = repulsive along en = (xi - xj)/r.
    const double fn = (-dashpot * sidata.vn - sinteringForce(c, g.equivalent_radius, g.neck_radius)) *
                      state_.gain(dashpot, dt, mobility);
    sidata.Fn = fn;

    // The overlap rate after this step's kick of the pair alone, dh/dt = -(vn + dt fn / meff).
    const double overlap_rate = -(sidata.vn + dt * fn * pair_mobility);
    if (state_.jumps(overlap_rate, dt, sidata.deltan, g.equivalent_radius))
      liggghts::reportOverlapJump(lmp, "sintering", atom->tag[sidata.i],
                                  sidata.is_wall ? 0 : atom->tag[sidata.j], sidata.is_wall,
                                  overlapChangeRatio(overlap_rate, dt, sidata.deltan, g.equivalent_radius),
                                  state_.max_overlap_change, sidata.deltan, g.equivalent_radius, dt);

    if (wall_)
      for (liggghts::WallContactSink *sink : state_.wall_sinks)
        sink->addWallContact({sidata.i,
                              sidata.jtype,
                              {sidata.en[0], sidata.en[1], sidata.en[2]},
                              sidata.r,
                              sidata.deltan,
                              sidata.area_ratio,
                              {sidata.v_j[0], sidata.v_j[1], sidata.v_j[2]},
                              tangential_});

    const double scale = sidata.is_wall ? sidata.area_ratio : 1.0;
    for (int k = 0; k < 3; ++k) {
      i_forces.delta_F[k] += scale * fn * sidata.en[k];
      j_forces.delta_F[k] -= fn * sidata.en[k];
    }
  }

private:
  // Whether the pair style or wall that owns this model pairs it with `tangential sintering`.
  bool tangentialIsSintering() const {
    if (auto *pair = dynamic_cast<LAMMPS_NS::PairGran *>(owner_))
      return pair->contact_match("tangential", "sintering");
    if (auto *wall = dynamic_cast<LAMMPS_NS::FixWallGran *>(owner_))
      return wall->contact_match("tangential", "sintering");
    return false;
  }

  sintering::liggghts::ModelState state_;
  IContactHistorySetup *owner_;
  bool wall_;
  bool tangential_ = false;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif
