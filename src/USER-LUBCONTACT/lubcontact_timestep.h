/* -*- c++ -*- ----------------------------------------------------------
   LubContact: the largest stable timestep of the explicit integration of
   one type pair, as a pure function (the pair style prints it at run
   set-up; the unit tests and tests/python/test_pair_timestep.py hold it to
   the documented modes and to what runs do).  No LAMMPS here.
   Equations: docs/pair_lubcontact.rst, "Largest stable timestep".
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_TIMESTEP_H
#define LUBCONTACT_TIMESTEP_H

#include "lubcontact_kernels.h"

#include <cmath>

namespace LubContact {

// The pair modes whose explicit integration may limit the timestep.
enum class TimestepMode : int { Normal = 0, Tangential = 1, Rotation = 2 };
constexpr int NMODES = 3;

inline const char *timestep_mode_name(TimestepMode mode)
{
  static const char *const names[NMODES] = {"normal contact spring and squeeze lubrication",
                                            "tangential spring and shear lubrication",
                                            "pump lubrication of rotations"};
  return names[static_cast<int>(mode)];
}

struct TimestepLimit {
  double dt;            // the largest stable timestep ...
  TimestepMode mode;    // ... and the mode that sets it
};

// moment of inertia of a solid sphere over m a^2
constexpr double SOLID_SPHERE_INERTIA = 0.4;

/* Of two spheres (masses mi, mj, radii ai, aj) of a type pair with
   coefficients c, under the pass settings step (lubrication, pump form,
   series, gap_scale), at the pair's h_min: the smallest critical step
   (critical_timestep(), lubcontact_kernels.h) of three modes,
     normal:     m = mi mj / (mi + mj), k_n + 5/4 k_rep h_min^(-9/4), 6 pi eta A_sq
     tangential: m / 3.5, k_t, 6 pi eta A_sh
     rotation:   Ii Ij / (Ii + Ij) with I = 0.4 m a^2, no spring, pi eta A_pu.
   (A tangential push at the surface of a solid sphere moves the surface 3.5
   times as far as the same push at its centre.)                          */
inline TimestepLimit stable_timestep(double mi, double ai, double mj, double aj,
                                     const PairCoefficients &c, const PairStep &step)
{
  const double h = pair_gap_length(c.hmin, ai, aj, step.gap_scale);
  const Resistance res = pair_resistance(ai, aj, h, step.level, step.form, step.series);
  const double m = mi * mj / (mi + mj);
  const double ii = SOLID_SPHERE_INERTIA * mi * ai * ai, ij = SOLID_SPHERE_INERTIA * mj * aj * aj;
  const double six_pi_eta = 6.0 * PI * c.eta;
  // d/dh of the repulsion k_rep h^(-5/4)
  const double repulsion_stiffness = 1.25 * c.krep / (h * h * std::sqrt(std::sqrt(h)));
  const double dt[NMODES] = {
      critical_timestep(m, c.kn + repulsion_stiffness, six_pi_eta * res.squeeze),
      critical_timestep(m / (1.0 + 1.0 / SOLID_SPHERE_INERTIA), c.kt, six_pi_eta * res.shear),
      critical_timestep(ii * ij / (ii + ij), 0.0, PI * c.eta * res.pump)};
  TimestepLimit limit{dt[0], TimestepMode::Normal};
  for (int k = 1; k < NMODES; k++)
    if (dt[k] < limit.dt) limit = {dt[k], static_cast<TimestepMode>(k)};
  return limit;
}

}    // namespace LubContact

#endif
