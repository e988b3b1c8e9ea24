// Registers `cohesion dembond` with the factories of an unmodified LIGGGHTS 3.8 when this library
// is loaded (LD_PRELOAD): the model name in ContactModels::Factory, and one pair style variant per
// supported normal/tangential combination in PairStyles::Factory (LIGGGHTS picks a variant by
// the hash code of its models, so each combination is a template instantiation here).
#include "cohesion_model_dembond.h"

#include "granular_pair_style.h"
#include "pair_gran_base.h"

namespace {

using namespace LIGGGHTS;
using namespace LIGGGHTS::ContactModels;

template <int NORMAL, int TANGENTIAL>
PairStyles::IGranularPairStyle *create(LAMMPS *lmp, PairGran *parent, const int64_t hash)
{
  typedef GranStyle<NORMAL, TANGENTIAL, COHESION_DEMBOND, ROLLING_OFF, SURFACE_DEFAULT> Style;
  return new PairStyles::Granular<ContactModel<Style> >(lmp, parent, hash);
}

template <int NORMAL, int TANGENTIAL>
void add(PairStyles::Factory &factory)
{
  typedef GranStyle<NORMAL, TANGENTIAL, COHESION_DEMBOND, ROLLING_OFF, SURFACE_DEFAULT> Style;
  factory.addStyle("gran", Style::HASHCODE, &create<NORMAL, TANGENTIAL>);
}

struct Register {
  Register()
  {
    ContactModels::Factory::instance().addCohesionModel("dembond", COHESION_DEMBOND);
    PairStyles::Factory &factory = PairStyles::Factory::instance();
    add<HOOKE, TANGENTIAL_HISTORY>(factory);
    add<HOOKE, TANGENTIAL_NO_HISTORY>(factory);
    add<HOOKE, TANGENTIAL_OFF>(factory);
    add<HERTZ, TANGENTIAL_HISTORY>(factory);
    add<HERTZ, TANGENTIAL_NO_HISTORY>(factory);
    add<HERTZ, TANGENTIAL_OFF>(factory);
  }
};

Register register_dembond;

}  // namespace
