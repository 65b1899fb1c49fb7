// LIGGGHTS tangential model `sintering`: Eq. (2b) of Wang & Chen (2012) through sintering_law.h,
// with the torque -(1/2) r_ij x F_ij of Sect. 2.1 (lever arm d/2 for both spheres; for a wall the
// contact lies on the wall plane, at the distance r from the centre).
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
    const Coefficients &c = state_.parameters.at(sidata.itype, sidata.jtype);
    const liggghts::ContactGeometry g =
        liggghts::contactGeometry(c, sidata.is_wall, sidata.radi, sidata.radj, sidata.deltan);
    const double dashpot = tangentialDashpot(c, g.equivalent_radius, g.neck_radius);
    if (dashpot == 0.0)
      return;

    // du/dt of Eq. (2b): relative velocity of the two surfaces at the contact point, tangential part.
    const double lever = sidata.is_wall ? sidata.r : 0.5 * sidata.r;
    const double *en = sidata.en;
    double vrel[3], spin[3];
    for (int k = 0; k < 3; ++k) {
      vrel[k] = sidata.v_i[k] - sidata.v_j[k];
      spin[k] = sidata.omega_i[k] + (sidata.is_wall ? 0.0 : sidata.omega_j[k]);
    }
    const double vn = vrel[0] * en[0] + vrel[1] * en[1] + vrel[2] * en[2];
    const double spin_cross_en[3] = {spin[1] * en[2] - spin[2] * en[1], spin[2] * en[0] - spin[0] * en[2],
                                     spin[0] * en[1] - spin[1] * en[0]};
    double slip[3];
    for (int k = 0; k < 3; ++k)
      slip[k] = vrel[k] - vn * en[k] - lever * spin_cross_en[k];

    const double dt = update->dt;
    const double mass = slidingShare(sidata, lever);
    if (state_.unstable(dashpot, dt, mass))
      liggghts::reportUnstableDashpot(
          lmp, "tangential", atom->tag[sidata.i], sidata.is_wall ? 0 : atom->tag[sidata.j], sidata.is_wall,
          dashpot, dt, mass, state_.parameters.massScaling(), g.neck_radius / g.equivalent_radius);
    const double gain = dashpot * state_.gain(dashpot, dt, mass);

    // Eq. (2b) and the torque (-lever en) x F, the same on both spheres (Sect. 2.1).
    const double scale = sidata.is_wall ? sidata.area_ratio : 1.0;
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
  // Share of the sliding-mode mass this contact may use (sintering_law.h slidingMass, contactMass).
  double slidingShare(const SurfacesIntersectData &sidata, double lever) const {
    using namespace sintering;
    constexpr double kSphereInertia = 0.4; // I = 2/5 m r^2, as LIGGGHTS integrates spheres
    const double inertia_i = kSphereInertia * sidata.mi * sidata.radi * sidata.radi;
    if (sidata.is_wall)
      return contactMass(slidingMass(sidata.mi, 0.0, inertia_i, 0.0, lever), state_.contacts.at(sidata.i) + 1,
                         1);
    const double inertia_j = kSphereInertia * sidata.mj * sidata.radj * sidata.radj;
    return contactMass(slidingMass(sidata.mi, sidata.mj, inertia_i, inertia_j, lever),
                       state_.contacts.at(sidata.i), state_.contacts.at(sidata.j));
  }

  sintering::liggghts::ModelState state_;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif
