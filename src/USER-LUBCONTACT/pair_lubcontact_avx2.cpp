/* ----------------------------------------------------------------------
   LubContact package: the force loop of pair_style lubcontact built for
   AVX2 and FMA (CMake compiles this file alone with -mavx2 -mfma, on
   x86-64).  The pair style runs it only when the CPU reports both
   (PairLubContact::cpu_has_avx2), unless told otherwise by its kernel
   keyword.  The physics is the same source as the generic loop's:
   pair_lubcontact_loop.h over the 3-vectors of lubcontact_vec3_avx2.h.
------------------------------------------------------------------------- */

// the kernels' functions get their own symbols here (see lubcontact_kernels.h)
#define LUBCONTACT_ISA avx2

#include "lubcontact_kernels.h"
#include "lubcontact_vec3_avx2.h"

#include "pair_lubcontact_loop.h"

using namespace LAMMPS_NS;

void PairLubContact::eval_avx2()
{
  eval_instance<LubContact::Vec3Avx2>();
}
