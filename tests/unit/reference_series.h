// Independent long-double transcription of the lubrication resistances of
// docs/physics.rst section Lubrication, from the particle diameters (d_i, d_j) and
// the surface gap h; it never calls lubcontact_kernels.h.  Shared by the
// unit tests of the resistances and of the whole pair force.

#ifndef LUBCONTACT_REFERENCE_SERIES_H
#define LUBCONTACT_REFERENCE_SERIES_H

#include <cmath>

namespace reference {

typedef long double ld;

const ld PI_L = 3.141592653589793238462643383279502884L;

/* ---- independent transcription of docs/physics.rst, section Lubrication ----
   a_i = d_i/2, beta = d_j/d_i, xi = h/a_i = 2h/d_i, L = ln(1/xi)             */

struct OneSide {
  ld a, beta, xi, L;
};

inline OneSide side(ld di, ld dj, ld h)
{
  OneSide s;
  s.a = di / 2.0L;
  s.beta = dj / di;
  s.xi = 2.0L * h / di;
  s.L = std::log(di / (2.0L * h));
  return s;
}

// a_sq (a length), written with powl and the leading term as a*^2/h where
// a* = d_i d_j / (2 (d_i + d_j)) is the reduced radius.
inline ld ref_squeeze(ld di, ld dj, ld h)
{
  const OneSide s = side(di, dj, h);
  const ld b = s.beta;
  const ld astar = di * dj / (2.0L * (di + dj));
  const ld lead = astar * astar / h;
  const ld c_ln = (1.0L + 7.0L * b + std::pow(b, 2)) / (5.0L * std::pow(1.0L + b, 3));
  const ld c_xiln =
      (1.0L + 18.0L * b - 29.0L * std::pow(b, 2) + 18.0L * std::pow(b, 3) + std::pow(b, 4)) /
      (21.0L * std::pow(1.0L + b, 4));
  return lead + s.a * (c_ln * s.L + c_xiln * s.xi * s.L);
}

inline ld ref_shear(ld di, ld dj, ld h)
{
  const OneSide s = side(di, dj, h);
  const ld b = s.beta;
  const ld c_ln = 4.0L * b * (2.0L + b + 2.0L * std::pow(b, 2)) / (15.0L * std::pow(1.0L + b, 3));
  const ld c_xiln = 4.0L *
      (16.0L - 45.0L * b + 58.0L * std::pow(b, 2) - 45.0L * std::pow(b, 3) +
       16.0L * std::pow(b, 4)) /
      (375.0L * std::pow(1.0L + b, 4));
  return s.a * (c_ln * s.L + c_xiln * s.xi * s.L);
}

// dimensionless a_pu, seed (Ness & Sun / old lubricate/poly) form
inline ld ref_pump_seed(ld di, ld dj, ld h)
{
  const OneSide s = side(di, dj, h);
  const ld b = s.beta;
  return b * (4.0L + b) / (10.0L * std::pow(1.0L + b, 2)) * s.L +
      (32.0L - 33.0L * b + 83.0L * std::pow(b, 2) + 43.0L * std::pow(b, 3)) /
      (250.0L * std::pow(1.0L + b, 3)) * s.xi * s.L;
}

// dimensionless a_pu, Kim & Karrila eq. 9.27 form
inline ld ref_pump_kk(ld di, ld dj, ld h)
{
  const OneSide s = side(di, dj, h);
  const ld b = s.beta;
  return 2.0L * b / (5.0L * (1.0L + b)) * s.L +
      2.0L * (8.0L + 6.0L * b + 33.0L * std::pow(b, 2)) / (125.0L * std::pow(1.0L + b, 2)) * s.xi *
      s.L;
}

/* ---- Jeffrey & Onishi 1984 near-contact forms, in their own variables ----
   lambda = a_j / a_i, xi = 2 h / (a_i + a_j), L = ln(1/xi); the resistance
   (a length) is a_i times the scalar function:
     X^A_11 = g1 / xi + g2 L + g3 xi L   (eq. 3.19)
     Y^A_11 = g2 L + g3 xi L              (eq. 4.15)                        */

struct JeffreyOnishi {
  ld a, lambda, xi, L;
};

inline JeffreyOnishi jo_side(ld di, ld dj, ld h)
{
  JeffreyOnishi s;
  s.a = di / 2.0L;
  s.lambda = dj / di;
  s.xi = 4.0L * h / (di + dj);
  s.L = std::log(1.0L / s.xi);
  return s;
}

inline ld ref_squeeze_jo(ld di, ld dj, ld h)
{
  const JeffreyOnishi s = jo_side(di, dj, h);
  const ld l = s.lambda, l1 = std::pow(1.0L + l, 3);
  const ld g1 = 2.0L * l * l / l1;
  const ld g2 = l * (1.0L + 7.0L * l + l * l) / (5.0L * l1);
  const ld g3 =
      (1.0L + 18.0L * l - 29.0L * l * l + 18.0L * std::pow(l, 3) + std::pow(l, 4)) / (42.0L * l1);
  return s.a * (g1 / s.xi + g2 * s.L + g3 * s.xi * s.L);
}

inline ld ref_shear_jo(ld di, ld dj, ld h)
{
  const JeffreyOnishi s = jo_side(di, dj, h);
  const ld l = s.lambda, l1 = std::pow(1.0L + l, 3);
  const ld g2 = 4.0L * l * (2.0L + l + 2.0L * l * l) / (15.0L * l1);
  const ld g3 = 2.0L *
      (16.0L - 45.0L * l + 58.0L * l * l - 45.0L * std::pow(l, 3) + 16.0L * std::pow(l, 4)) /
      (375.0L * l1);
  return s.a * (g2 * s.L + g3 * s.xi * s.L);
}

}    // namespace reference

#endif
