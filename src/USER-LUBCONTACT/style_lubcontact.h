/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: every style of the package, one line each.

   Each header also carries LAMMPS's own PairStyle()/ComputeStyle()/FixStyle() line, so
   the folder can be dropped into a LAMMPS source tree; this list serves the
   runtime registration (lubcontact_register, lammpsplugin_init).
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_STYLE_LIST_H
#define LUBCONTACT_STYLE_LIST_H

#include "compute_lubcontact_micro.h"
#include "compute_lubcontact_stress.h"
#include "fix_lubcontact_drag.h"
#include "pair_lubcontact.h"

// X(style name, class)
#define LUBCONTACT_PAIR_STYLES(X) X(lubcontact, PairLubContact)
#define LUBCONTACT_COMPUTE_STYLES(X) \
  X(lubcontact/stress, ComputeLubContactStress) X(lubcontact/micro, ComputeLubContactMicro)
#define LUBCONTACT_FIX_STYLES(X) X(lubcontact/drag, FixLubContactDrag)

#endif
