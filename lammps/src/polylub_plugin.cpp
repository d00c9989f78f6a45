// polylub LAMMPS plugin entry point: registers pair_style polylub and
// polylub/omp.  The descriptor is our own declaration of the documented
// plugin ABI (lammpsplugin_abi.h).

#include "lammpsplugin_abi.h"

#include "lammps.h"
#include "pair_polylub.h"

using namespace LAMMPS_NS;

namespace {

void *create_polylub(void *lmp) { return static_cast<Pair *>(new PairPolylub(static_cast<LAMMPS *>(lmp))); }
void *create_polylub_omp(void *lmp)
{
  return static_cast<Pair *>(new PairPolylubOMP(static_cast<LAMMPS *>(lmp)));
}

}  // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = reinterpret_cast<polylub_plugin_register>(regfunc);
  // the loader compares this string with the running LAMMPS: take it from the
  // instance (the plugin depends only on the stable Pair interface)
  const char *version = static_cast<LAMMPS *>(lmp)->version;

  auto add = [&](const char *name, const char *info, decltype(polylub_plugin_descriptor{}.creator.v1) creator) {
    polylub_plugin_descriptor d{};
    d.version = version;
    d.style = "pair";
    d.name = name;
    d.info = info;
    d.author = "polylub project";
    d.creator.v1 = creator;
    d.handle = handle;
    reg(&d, lmp);
  };
  add("polylub", "polylub near-field lubrication between unequal spheres (any form of the core, stresslet virial)",
      &create_polylub);
  add("polylub/omp", "polylub near-field lubrication, OpenMP threads (deterministic, race-free)",
      &create_polylub_omp);
}
