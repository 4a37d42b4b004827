/* ----------------------------------------------------------------------
   LubContact package: the force loop of pair_style lubcontact built for
   AVX2 and FMA (CMake compiles this file alone with -mavx2 -mfma, on
   x86-64).  The pair style runs it only when the CPU reports both
   (PairLubContact::cpu_has_avx2), unless told otherwise by its kernel
   keyword.  Two forms:
   - pair_lubcontact_loop.h over the 3-vectors of lubcontact_vec3_avx2.h,
     the generic loop's source, one pair at a time: for the passes that
     tally energy, virial or per-pair results, and when atoms of one type
     differ in radius;
   - the lane form (pair_lubcontact_lanes.h) for every other pass: four
     pairs at a time, one per lane of an AVX2 register
     (lubcontact_lanes_avx2.h), the same equations, so that a pair's long
     chain of square root, divisions and logarithm overlaps with three
     others and the branches on the gap become masks.
   eval_avx2_one_pair() is also what the AVX-512 build runs for its
   tallying passes.
------------------------------------------------------------------------- */

// the kernels' functions get their own symbols here (see lubcontact_kernels.h)
#define LUBCONTACT_ISA avx2

#include "lubcontact_kernels.h"
#include "lubcontact_lanes_avx2.h"
#include "lubcontact_vec3_avx2.h"

#include "pair_lubcontact_lanes.h"
#include "pair_lubcontact_loop.h"

using namespace LAMMPS_NS;

void PairLubContact::eval_avx2_one_pair()
{
  eval_instance<LubContact::Vec3Avx2>();
}

void PairLubContact::eval_avx2()
{
  eval_lane_form<LubContact::Lanes4>();
}
