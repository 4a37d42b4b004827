/* ----------------------------------------------------------------------
   LubContact package: the lane form of pair_style lubcontact's force loop
   built for AVX-512 (CMake compiles this file alone with -mavx2 -mfma
   -mavx512f -mavx512dq, on x86-64): eight pairs at a time, one per lane of
   a 512-bit register (lubcontact_lanes_avx512.h), the same source as the
   AVX2 build's four-pair form (pair_lubcontact_lanes.h).  The pair style
   runs it only when the CPU reports AVX-512 F and DQ besides AVX2 and FMA
   (PairLubContact::cpu_has_avx512), for kernel auto or avx512; the passes
   that tally and types of several sizes go to the AVX2 one-pair loop.
------------------------------------------------------------------------- */

// the kernels' functions get their own symbols here (see lubcontact_kernels.h)
#define LUBCONTACT_ISA avx512

#include "lubcontact_kernels.h"
#include "lubcontact_lanes_avx512.h"
#include "lubcontact_vec3_avx2.h"

#include "pair_lubcontact_lanes.h"

using namespace LAMMPS_NS;

void PairLubContact::eval_avx512()
{
  eval_lane_form<LubContact::Lanes8>();
}
