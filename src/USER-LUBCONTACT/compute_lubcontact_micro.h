/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: compute lubcontact/micro
   Microstructure of pair lubcontact's interacting pairs, from the force pass:
   coordination numbers, fabric tensors, mean gap, relative speeds, PDF(h).
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(lubcontact/micro,ComputeLubContactMicro);
// clang-format on
#else

#ifndef LMP_COMPUTE_LUBCONTACT_MICRO_H
#define LMP_COMPUTE_LUBCONTACT_MICRO_H

#include "compute_lubcontact.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeLubContactMicro : public ComputeLubContact {
 public:
  // entries of the global vector
  enum Entry {
    Z_CONTACT = 0,                          // Z_c
    Z_HMIN,                                 // pairs with h < h_min per particle
    Z_HMAX,                                 // pairs with h < h_max per particle
    FABRIC,                                 // A: xx yy zz xy xz yz
    FABRIC_CONTACT = FABRIC + 6,            // A_c
    MEAN_GAP = FABRIC_CONTACT + 6,          // <h>
    MEAN_VN,                                // <|V_n|>
    MEAN_VT,                                // <|V_t|>
    N_OPENING,                              // pairs with dh/dt > 0
    N_CLOSING,                              // pairs with dh/dt <= 0
    FABRIC_PRINCIPAL,                       // eigenvalues of A, largest first
    FABRIC_ANGLE = FABRIC_PRINCIPAL + 3,    // angle of A's major axis in the xy plane, degrees
    NENTRY
  };

  ComputeLubContactMicro(class LAMMPS *, int, char **);
  ~ComputeLubContactMicro() override;
  void init() override;
  bool begin_pass(bigint step, bool setup) override;
  void compute_vector() override;
  void compute_array() override;
  void observe(const LubContactPairRecord &pair) override;

 protected:
  double fc_min;                      // contact force a contact must exceed to count in Z_c
  double stress_min;                  // and the stress |r| |F| / V it must exceed
  std::string stress_min_variable;    // equal-style variable giving stress_min, or empty
  int stress_min_index = -1;
  double volume = 0.0;    // of the box, at the pass
  int nbins;              // PDF(h) bins (0: no array)
  double pdf_lo, pdf_hi;
  // local sums, in this order (reduced together)
  enum Sum {
    S_NHMAX = 0,
    S_NHMIN,
    S_NC,
    S_NN,
    S_NCNN = S_NN + 6,
    S_GAP = S_NCNN + 6,
    S_VN,
    S_VT,
    S_OPEN,
    S_CLOSE,
    NSUM
  };
  double sums[NSUM];
  std::vector<double> hist_local;
  double **pdf;
  bigint array_step;
  void reset_sums() override;
};

}    // namespace LAMMPS_NS

#endif
#endif
