// LIGGGHTS tangential model `sintering`: Eq. (2b) of Wang & Chen (2012) through sintering_law.h,
// with the torque -(1/2) r_ij x F_ij of Sect. 2.1 (lever arm d/2 for both spheres; for a wall the
// contact lies on the wall plane, at the distance r from the centre). It runs after `model sintering`
// (the only combination registered, register_sintering.cpp), which computes the contact's dashpot.
#ifndef TANGENTIAL_MODEL_SINTERING_H
#define TANGENTIAL_MODEL_SINTERING_H

#include "atom.h"
#include "contact_models.h"
#include "sintering_liggghts.h"
#include "tangential_model_base.h"
#include "update.h"

namespace LIGGGHTS {
namespace ContactModels {

template <> class TangentialModel<TANGENTIAL_SINTERING> : public TangentialModelBase {
public:
  TangentialModel(LAMMPS *lmp, IContactHistorySetup *hsetup, ContactModelBase *cmb)
      : TangentialModelBase(lmp, hsetup, cmb), state_(lmp) {}

  void registerSettings(Settings &settings) { state_.registerSettings(settings); }
  void postSettings(IContactHistorySetup *, ContactModelBase *) {}
  void connectToProperties(PropertyRegistry &) { state_.connect("tangential sintering", true); }
  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}

  void surfacesIntersect(const SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
    using namespace sintering;
    if (sidata.contact_flags)
      *sidata.contact_flags |= CONTACT_TANGENTIAL_MODEL;
    const double dashpot = sidata.gammat; // eta c_t of Eq. (2b), set by the normal model
    if (dashpot == 0.0)
      return;

    // du/dt of Eq. (2b): relative velocity of the two surfaces at the contact point, tangential part
    // (sidata.vn is its normal part, from LIGGGHTS' surface model).
    const bool wall = sidata.is_wall;
    const double lever = wall ? sidata.r : 0.5 * sidata.r;
    const double *en = sidata.en, *vi = sidata.v_i, *vj = sidata.v_j, *wi = sidata.omega_i,
                 *wj = sidata.omega_j;
    // Named scalars rather than small arrays: GCC would store such arrays and reload them as pairs,
    // a store-forwarding stall that costs a quarter of this model's time.
    const double spin_x = wall ? wi[0] : wi[0] + wj[0];
    const double spin_y = wall ? wi[1] : wi[1] + wj[1];
    const double spin_z = wall ? wi[2] : wi[2] + wj[2];
    const double vn = sidata.vn;
    const double slip[3] = {vi[0] - vj[0] - vn * en[0] - lever * (spin_y * en[2] - spin_z * en[1]),
                            vi[1] - vj[1] - vn * en[1] - lever * (spin_z * en[0] - spin_x * en[2]),
                            vi[2] - vj[2] - vn * en[2] - lever * (spin_x * en[1] - spin_y * en[0])};

    const double dt = update->dt;
    const double sliding = wall ? sphereSlidingMobility(sidata.mi, sidata.radi, lever)
                                : slidingMobility(sidata.mi, sidata.radi, sidata.mj, sidata.radj, lever);
    const double mobility = state_.contacts.mobility(sliding, sidata.i, sidata.j, wall);
    if (state_.unstable(dashpot, dt, mobility))
      reportUnstable(sidata, dashpot, dt, mobility);
    const double gain = dashpot * state_.gain(dashpot, dt, mobility);

    // Eq. (2b) and the torque (-lever en) x F, the same on both spheres (Sect. 2.1).
    const double scale = wall ? sidata.area_ratio : 1.0;
    double force[3];
    for (int k = 0; k < 3; ++k)
      force[k] = -gain * slip[k];
    const double torque[3] = {-lever * (en[1] * force[2] - en[2] * force[1]),
                              -lever * (en[2] * force[0] - en[0] * force[2]),
                              -lever * (en[0] * force[1] - en[1] * force[0])};
    for (int k = 0; k < 3; ++k) {
      i_forces.delta_F[k] += scale * force[k];
      i_forces.delta_torque[k] += scale * torque[k];
      j_forces.delta_F[k] -= force[k];
      j_forces.delta_torque[k] += torque[k];
    }
  }

private:
  void reportUnstable(const SurfacesIntersectData &sidata, double dashpot, double dt, double mobility) {
    const sintering::liggghts::ContactGeometry g =
        sintering::liggghts::contactGeometry(state_.parameters.at(sidata.itype, sidata.jtype), sidata.is_wall,
                                             sidata.radi, sidata.radj, sidata.deltan);
    sintering::liggghts::reportUnstableDashpot(
        lmp, "tangential", atom->tag[sidata.i], sidata.is_wall ? 0 : atom->tag[sidata.j], sidata.is_wall,
        dashpot, dt, mobility, state_.parameters.massScaling(), g.neck_radius / g.equivalent_radius);
  }

  sintering::liggghts::ModelState state_;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif
