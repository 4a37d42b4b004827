/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: the LAMMPS API differences between the releases the
   package is built against, so that the styles' code reads the same for all.

   Tested with 29Sep2021 (Debian 12's liblammps) and 4Feb2025.  The
   package's CMake passes LUBCONTACT_LAMMPS_VERSION (YYYYMMDD of the LAMMPS
   it compiles against, from the configure probe).  LAMMPS itself has no
   numeric version macro to fall back on (version.h of both releases defines
   only the string LAMMPS_VERSION, e.g. "4 Feb 2025"), so without it (the
   folder dropped into a LAMMPS source tree) the current API is assumed; for a
   tree older than 24Mar2022 add -DLUBCONTACT_LAMMPS_VERSION=<YYYYMMDD> to its
   compiler flags.

   What differs, and where it is handled:
   - neighbour list requests (24Mar2022): neighbor->request() plus writing
     requests[i]->history became add_request(this, NeighConst::REQ_HISTORY);
     NeighRequest's members are no longer public.
                        -> LUBCONTACT_API_2022 (PairLubContact::init_style)
   - destructors: Pointers::~Pointers() became noexcept(false), so a class
     that is both a LAMMPS style and another polymorphic base must declare
     that base's destructor alike.            -> LUBCONTACT_LAMMPS_DTOR_NOEXCEPT
   Alike in both (no shim needed): modify->replace_fix() returning the new
   Fix * (used to turn the placeholder into fix NEIGH_HISTORY), add_fix(),
   find_fix(), utils::numeric()/inumeric() on const char *, and 'override'
   on every virtual the styles redefine.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_COMPAT_H
#define LUBCONTACT_COMPAT_H

#include "pointers.h"

#include <type_traits>

#ifndef LUBCONTACT_LAMMPS_VERSION
#define LUBCONTACT_LAMMPS_VERSION 99999999
#endif

// the release that introduced add_request()
#define LUBCONTACT_API_2022 (LUBCONTACT_LAMMPS_VERSION >= 20220324)

// noexcept(...) as LAMMPS's own destructors have it
#define LUBCONTACT_LAMMPS_DTOR_NOEXCEPT \
  noexcept(std::is_nothrow_destructible<LAMMPS_NS::Pointers>::value)

#endif
