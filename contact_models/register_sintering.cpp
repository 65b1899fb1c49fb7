// Registers the sintering models and the combinations users may choose with LIGGGHTS' factories,
// from a static initialiser: linked into liggghts-sinter, or preloaded into the stock liggghts.
//   pair_style gran model sintering tangential sintering   (and fix wall/gran ... model sintering ...)
//   pair_style gran model sintering tangential off         (eta = 0 scenes)
// Any other combination with a sintering model fails with LIGGGHTS' own "Unknown ... model".
#include <map>
#include <string>

#include "fix_insert_stream.h" // fix_insert_stream_predefined.h, pulled in below, does not include its base
#include "fix_sinter_adapt.h"
#include "fix_sinter_implicit.h"
#include "granular_styles.h"
#include "modify.h"
#include "normal_model_sintering.h"
#include "sintering_styles.h"
#include "tangential_model_sintering.h"

namespace {

// Modify keeps its table of fix styles private. An explicit template instantiation may name a
// private member (access checking does not apply there); this one hands out a pointer to it.
using FixCreator = LAMMPS_NS::Fix *(*)(LAMMPS_NS::LAMMPS *, int, char **);
using FixTable = std::map<std::string, FixCreator>;
struct ModifyFixTable {
  using type = FixTable *LAMMPS_NS::Modify::*;
  friend type fixTableMember(ModifyFixTable);
};
template <typename Tag, typename Tag::type Member> struct ExposeMember {
  friend typename Tag::type fixTableMember(Tag) { return Member; }
};
template struct ExposeMember<ModifyFixTable, &LAMMPS_NS::Modify::fix_map>;

template <typename FixType> LAMMPS_NS::Fix *createFix(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg) {
  return new FixType(lmp, narg, arg);
}

using namespace LIGGGHTS;
using namespace LIGGGHTS::ContactModels;

template <typename Style>
PairStyles::IGranularPairStyle *createPair(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *parent,
                                           const int64_t hash) {
  sintering::liggghts::registerFixStyles(lmp);
  return new PairStyles::Granular<ContactModel<Style>>(lmp, parent, hash);
}

template <typename Style>
Walls::IGranularWall *createWall(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::FixWallGran *parent, const int64_t hash) {
  sintering::liggghts::registerFixStyles(lmp);
  return new Walls::Granular<ContactModel<Style>>(lmp, parent, hash);
}

template <int Normal, int Tangential> void registerCombination() {
  using Style = GranStyle<Normal, Tangential, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT>;
  PairStyles::Factory::instance().addStyle("gran", Style::HASHCODE, &createPair<Style>);
  Walls::Factory::instance().addStyle("gran", Style::HASHCODE, &createWall<Style>);
}

struct RegisterSinteringModels {
  RegisterSinteringModels() {
    ContactModels::Factory::instance().addNormalModel("sintering", NORMAL_SINTERING);
    ContactModels::Factory::instance().addTangentialModel("sintering", TANGENTIAL_SINTERING);
    registerCombination<NORMAL_SINTERING, TANGENTIAL_SINTERING>();
    registerCombination<NORMAL_SINTERING, TANGENTIAL_OFF>();
  }
};

const RegisterSinteringModels kRegisterSinteringModels;

} // namespace

void sintering::liggghts::registerFixStyles(LAMMPS_NS::LAMMPS *lmp) {
  FixTable &table = *(lmp->modify->*fixTableMember(ModifyFixTable{}));
  table["sinter/implicit"] = &createFix<FixSinterImplicit>;
  table["sinter/adapt"] = &createFix<FixSinterAdapt>;
}
