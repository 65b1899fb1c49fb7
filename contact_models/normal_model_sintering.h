// LIGGGHTS normal model `sintering`: Eq. (2a) of Wang & Chen (2012) through sintering_law.h.
//   pair_style gran model sintering [implicitDashpot on|off] [stabilityCheck on|off] tangential ...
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
      : NormalModelBase(lmp, hsetup, cmb), parameters_(lmp), contacts_(lmp), wall_(cmb->is_wall()) {}

  void registerSettings(Settings &settings) {
    settings.registerOnOff("implicitDashpot", implicit_, true);
    settings.registerOnOff("stabilityCheck", stability_check_, true);
  }
  void postSettings(IContactHistorySetup *, ContactModelBase *) {}
  void connectToProperties(PropertyRegistry &) {
    parameters_.connect("model sintering", false);
    contacts_.connect();
  }
  double stressStrainExponent() { return 1.0; }

  void beginPass(SurfacesIntersectData &, ForceData &, ForceData &) {
    if (!wall_)
      contacts_.count();
  }
  void endPass(SurfacesIntersectData &, ForceData &, ForceData &) {}
  void surfacesClose(SurfacesCloseData &, ForceData &, ForceData &) {}

  void surfacesIntersect(SurfacesIntersectData &sidata, ForceData &i_forces, ForceData &j_forces) {
    using namespace sintering;
    if (sidata.contact_flags)
      *sidata.contact_flags |= CONTACT_NORMAL_MODEL;
    const Coefficients &c = parameters_.at(sidata.itype, sidata.jtype);
    const double rstar =
        sidata.is_wall ? wallEquivalentRadius(sidata.radi) : equivalentRadius(sidata.radi, sidata.radj);
    const double neck = neckRadius(c, rstar, sidata.deltan);
    const double dashpot = normalDashpot(c, neck);
    const double dt = update->dt;
    const double mass = sidata.is_wall
                            ? contactMass(sidata.mi, contacts_.at(sidata.i) + 1, 1)
                            : contactMass(sidata.meff, contacts_.at(sidata.i), contacts_.at(sidata.j));

    // Eq. (2a) with dh/dt = -vn (vn > 0 separating), positive = repulsive along en = (xi - xj)/r.
    double fn = -dashpot * sidata.vn - sinteringForce(c, rstar, neck);
    if (implicit_)
      fn *= implicitFactor(dashpot, dt, mass);
    else if (stability_check_ && stabilityNumber(dashpot, dt, mass) > kExplicitStabilityLimit)
      liggghts::reportUnstableDashpot(lmp, "normal", atom->tag[sidata.i],
                                      sidata.is_wall ? 0 : atom->tag[sidata.j], sidata.is_wall, dashpot, dt,
                                      mass, parameters_.massScaling(), neck / rstar);
    sidata.Fn = fn;

    const double scale = sidata.is_wall ? sidata.area_ratio : 1.0;
    for (int k = 0; k < 3; ++k) {
      i_forces.delta_F[k] += scale * fn * sidata.en[k];
      j_forces.delta_F[k] -= fn * sidata.en[k];
    }
  }

private:
  sintering::liggghts::Parameters parameters_;
  sintering::liggghts::ContactCounts contacts_;
  bool wall_;
  bool implicit_ = true;
  bool stability_check_ = true;
};

} // namespace ContactModels
} // namespace LIGGGHTS

#endif
