// lubcontact_stable_timestep: LubContact::stable_timestep() of one type pair
// on the command line, for tests/python/test_pair_timestep.py, which holds
// the estimate the pair style prints to it rather than re-deriving it.
//
//   lubcontact_stable_timestep m_i a_i m_j a_j eta h_min h_max k_n k_t mu_p k_rep
//                              [lubrication none|squeeze|full] [gap_scale absolute|diameter]
//
// prints "dt<TAB>mode" (dt with 17 significant digits).

#include "lubcontact_coefficients.h"
#include "lubcontact_timestep.h"

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace LubContact;

int main(int argc, char **argv)
{
  const int nfixed = 4 + NCOEFF;
  if (argc < 1 + nfixed || (argc - 1 - nfixed) % 2 != 0) {
    std::fprintf(stderr, "usage: %s m_i a_i m_j a_j %s [lubrication L] [gap_scale S]\n", argv[0],
                 coefficient_names().c_str());
    return 2;
  }
  double number[4 + NCOEFF];
  for (int k = 0; k < nfixed; k++) number[k] = std::strtod(argv[1 + k], nullptr);
  PairStep step = default_pair_step();
  for (int k = 1 + nfixed; k + 1 < argc; k += 2) {
    const std::string key = argv[k], value = argv[k + 1];
    if (key == "lubrication" && (value == "none" || value == "squeeze" || value == "full"))
      step.level = value == "none"
          ? Lubrication::None
          : (value == "squeeze" ? Lubrication::Squeeze : Lubrication::Full);
    else if (key == "gap_scale" && (value == "absolute" || value == "diameter"))
      step.gap_scale = value == "absolute" ? GapScale::Absolute : GapScale::PairDiameter;
    else {
      std::fprintf(stderr, "%s: unknown setting %s %s\n", argv[0], key.c_str(), value.c_str());
      return 2;
    }
  }
  const TimestepLimit limit = stable_timestep(number[0], number[1], number[2], number[3],
                                              coefficients_of(number + 4), step);
  std::printf("%.17g\t%s\n", limit.dt, timestep_mode_name(limit.mode));
  return 0;
}
