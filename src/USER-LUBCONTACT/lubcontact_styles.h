/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: every style of the package, one line each.

   Each header also carries LAMMPS's own PairStyle()/ComputeStyle()/FixStyle()
   line, which registers the style when the folder is dropped into a LAMMPS
   source tree; this list serves the runtime registration of liblubcontact.so
   (lubcontact_register, lammpsplugin_init).  Not named style_*.h: LAMMPS's
   CMake takes such a file in its src/ for a leftover of its make build.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_STYLE_LIST_H
#define LUBCONTACT_STYLE_LIST_H

#include "compute_lubcontact_micro.h"
#include "compute_lubcontact_stress.h"
#include "fix_lubcontact_drag.h"
#include "fix_lubcontact_shear_stress.h"
#include "pair_lubcontact.h"

// X(style name, class); the names are stringified (#name), so clang-format
// must not space out their slashes
// clang-format off
#define LUBCONTACT_PAIR_STYLES(X) X(lubcontact, PairLubContact)
#define LUBCONTACT_COMPUTE_STYLES(X) \
  X(lubcontact/stress, ComputeLubContactStress) X(lubcontact/micro, ComputeLubContactMicro)
#define LUBCONTACT_FIX_STYLES(X) \
  X(lubcontact/drag, FixLubContactDrag) X(lubcontact/shear_stress, FixLubContactShearStress)
// clang-format on

#endif
