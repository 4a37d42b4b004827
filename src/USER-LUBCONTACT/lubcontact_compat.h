/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: the LAMMPS API differences between the releases the
   package is built against, so that the styles' code reads the same for all.

   Tested with 29Sep2021 (Debian 12's liblammps) and 4Feb2025.  The build
   passes LUBCONTACT_LAMMPS_VERSION (YYYYMMDD of the LAMMPS it compiles
   against, from the configure probe); without it (the folder dropped into a
   LAMMPS source tree) the current API is assumed.

   What differs, and where it is handled:
   - neighbour list requests (24Mar2022): neighbor->request() plus writing
     requests[i]->history became add_request(this, NeighConst::REQ_HISTORY);
     NeighRequest's members are no longer public.   -> request_history_list()
   - forward/reverse communication (24Mar2022): comm->forward_comm_pair(this)
     etc. became comm->forward_comm(this).   -> forward_comm(), reverse_comm()
   - Pair::transfer_history gained two int arguments.
                                              -> LUBCONTACT_TRANSFER_HISTORY_EXTRA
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

#include "comm.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"
#include "pointers.h"

#include <type_traits>

#ifndef LUBCONTACT_LAMMPS_VERSION
#define LUBCONTACT_LAMMPS_VERSION 99999999
#endif

// release that introduced add_request() and the overloaded comm functions
#define LUBCONTACT_API_2022 (LUBCONTACT_LAMMPS_VERSION >= 20220324)

// noexcept(...) as LAMMPS's own destructors have it
#define LUBCONTACT_LAMMPS_DTOR_NOEXCEPT \
  noexcept(std::is_nothrow_destructible<LAMMPS_NS::Pointers>::value)

// void transfer_history(double *, double * LUBCONTACT_TRANSFER_HISTORY_EXTRA) override;
#if LUBCONTACT_API_2022
#define LUBCONTACT_TRANSFER_HISTORY_EXTRA , int, int
#else
#define LUBCONTACT_TRANSFER_HISTORY_EXTRA
#endif

namespace LubContactCompat {

// A default (half, newton as set) neighbour list for the pair style, with
// per-pair history kept by fix NEIGH_HISTORY; instance is the pair's instance_me.
inline void request_history_list(LAMMPS_NS::Neighbor *neighbor, LAMMPS_NS::Pair *pair, int instance)
{
#if LUBCONTACT_API_2022
  (void) instance;    // add_request() reads it itself
  neighbor->add_request(pair, LAMMPS_NS::NeighConst::REQ_HISTORY);
#else
  const int irequest = neighbor->request(pair, instance);
  neighbor->requests[irequest]->history = 1;
#endif
}

// Ghost-atom communication through the pair style's pack/unpack functions.
inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if LUBCONTACT_API_2022
  comm->forward_comm(pair);
#else
  comm->forward_comm_pair(pair);
#endif
}

inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if LUBCONTACT_API_2022
  comm->reverse_comm(pair);
#else
  comm->reverse_comm_pair(pair);
#endif
}

}    // namespace LubContactCompat

#endif
