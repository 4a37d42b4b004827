/* ----------------------------------------------------------------------
   LubContact package: adding the styles to a running LAMMPS.

   lubcontact_register(lmp)   for launchers and Python (ctypes)
   lammpsplugin_init(...)     for 'plugin load' in a LAMMPS with PLUGIN

   Compiled only into liblubcontact.so, whose CMake defines
   LUBCONTACT_LIBRARY_BUILD.  Dropped into a LAMMPS source tree, this file
   compiles to nothing: LAMMPS's own style headers register the styles there,
   and an lmp must not export a plugin entry point of its own.
------------------------------------------------------------------------- */

#ifdef LUBCONTACT_LIBRARY_BUILD

#include "lubcontact_register.h"

#include "lubcontact_styles.h"

#include "force.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "version.h"

#include <string>

using namespace LAMMPS_NS;

namespace {
template <typename T> Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}
template <typename T> Compute *compute_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
template <typename T> Fix *fix_creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
}    // namespace

extern "C" void lubcontact_register(void *lammps_handle)
{
  LAMMPS *lmp = static_cast<LAMMPS *>(lammps_handle);
#define LUBCONTACT_REGISTER_PAIR(key, Class) (*lmp->force->pair_map)[#key] = &pair_creator<Class>;
#define LUBCONTACT_REGISTER_COMPUTE(key, Class) \
  (*lmp->modify->compute_map)[#key] = &compute_creator<Class>;
#define LUBCONTACT_REGISTER_FIX(key, Class) (*lmp->modify->fix_map)[#key] = &fix_creator<Class>;
  LUBCONTACT_PAIR_STYLES(LUBCONTACT_REGISTER_PAIR)
  LUBCONTACT_COMPUTE_STYLES(LUBCONTACT_REGISTER_COMPUTE)
  LUBCONTACT_FIX_STYLES(LUBCONTACT_REGISTER_FIX)
#undef LUBCONTACT_REGISTER_PAIR
#undef LUBCONTACT_REGISTER_COMPUTE
#undef LUBCONTACT_REGISTER_FIX
}

extern "C" const char *lubcontact_styles()
{
  static std::string names;
  if (names.empty()) {
#define LUBCONTACT_NAME_PAIR(key, Class) names += "pair " #key ", ";
#define LUBCONTACT_NAME_COMPUTE(key, Class) names += "compute " #key ", ";
#define LUBCONTACT_NAME_FIX(key, Class) names += "fix " #key ", ";
    LUBCONTACT_PAIR_STYLES(LUBCONTACT_NAME_PAIR)
    LUBCONTACT_COMPUTE_STYLES(LUBCONTACT_NAME_COMPUTE)
    LUBCONTACT_FIX_STYLES(LUBCONTACT_NAME_FIX)
#undef LUBCONTACT_NAME_PAIR
#undef LUBCONTACT_NAME_COMPUTE
#undef LUBCONTACT_NAME_FIX
    names.resize(names.size() - 2);
  }
  return names.c_str();
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "LubContact developers";
  plugin.handle = handle;
  // kind: pair, compute or fix; version: v1 (pair creators) or v2 (the others)
#define LUBCONTACT_PLUGIN(kind, version, key, Class)                                    \
  plugin.style = #kind;                                                                 \
  plugin.name = #key;                                                                   \
  plugin.info = "LubContact " #kind " style " #key;                                     \
  plugin.creator.v##version = (lammpsplugin_factory##version *) &kind##_creator<Class>; \
  (*register_plugin)(&plugin, lmp);
#define LUBCONTACT_PLUGIN_PAIR(key, Class) LUBCONTACT_PLUGIN(pair, 1, key, Class)
#define LUBCONTACT_PLUGIN_COMPUTE(key, Class) LUBCONTACT_PLUGIN(compute, 2, key, Class)
#define LUBCONTACT_PLUGIN_FIX(key, Class) LUBCONTACT_PLUGIN(fix, 2, key, Class)
  LUBCONTACT_PAIR_STYLES(LUBCONTACT_PLUGIN_PAIR)
  LUBCONTACT_COMPUTE_STYLES(LUBCONTACT_PLUGIN_COMPUTE)
  LUBCONTACT_FIX_STYLES(LUBCONTACT_PLUGIN_FIX)
#undef LUBCONTACT_PLUGIN
#undef LUBCONTACT_PLUGIN_PAIR
#undef LUBCONTACT_PLUGIN_COMPUTE
#undef LUBCONTACT_PLUGIN_FIX
}

#endif    // LUBCONTACT_LIBRARY_BUILD
