/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: common base of the computes that read the force pass
   of pair_style lubcontact (not a style itself).
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_LUBCONTACT_H
#define LMP_COMPUTE_LUBCONTACT_H

#include "compute.h"
#include "lubcontact_kernels.h"
#include "pair_lubcontact.h"

namespace LAMMPS_NS {

// Component m (xx, yy, zz, xy, xz, yz) of a symmetric tensor built from
// vectors a, b is a[VOIGT_ROW[m]] * b[VOIGT_COL[m]].
const int VOIGT_ROW[6] = {0, 1, 2, 0, 0, 1};
const int VOIGT_COL[6] = {0, 1, 2, 1, 2, 2};

class ComputeLubContact : public Compute, public LubContactObserver {
 public:
  ComputeLubContact(class LAMMPS *, int, char **);
  ~ComputeLubContact() override;
  void init() override;
  bool begin_pass(bigint step, bool setup) override;
  void pair_deleted() override { pair = nullptr; }

 protected:
  PairLubContact *pair;    // the pair style observed, found at init
  bigint pass_step;        // step of the last force pass seen
  // pairs whose both atoms are in the group
  bool in_group(const LubContactPairRecord &p) const;
  // stop unless the last force pass is from the current step
  void require_current_pass();
  virtual void reset_sums() = 0;
};

}    // namespace LAMMPS_NS

#endif
