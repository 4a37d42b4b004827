/* -*- c++ -*- ----------------------------------------------------------
   LubContact: pair physics of one sphere pair, as pure functions.

   Nothing here knows about neighbour lists, communication or LAMMPS;
   parameters and per-pair numbers go in, forces come out.  pair_forces()
   at the end is the whole model of one pair; the pair style's one-pair
   loop, its SIMD loop, single() and the unit tests all call it.  It and
   the functions it calls are templates on the number type T: double, or a
   Batch of lubcontact_batch.h (one pair per lane), written in a small
   vocabulary (select, where, any, sqrt, log_positive, all) so that branches
   on a pair's gap become selections between lanes.
   Equations: docs/pair_lubcontact.rst (dimensionally consistent forms of
   Ness & Sun's lubrication resistances, Jeffrey & Onishi 1984).
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_KERNELS_H
#define LUBCONTACT_KERNELS_H

#include "lubcontact_batch.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__GNUC__)
#define LUBCONTACT_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define LUBCONTACT_ALWAYS_INLINE inline
#endif

namespace LubContact {

enum class Lubrication : int { None = 0, Squeeze = 1, Full = 2 };
enum class PumpForm : int { Seed = 0, KimKarrila = 1 };
// The O(ln) terms of the squeeze and shear series: the paper's (each side's
// own logarithm, the two sides averaged) or Jeffrey & Onishi's (a factor
// beta in the squeeze term, one logarithm of (a_i + a_j) / (2 h)).
enum class Series : int { Paper = 0, JeffreyOnishi = 1 };
// The relative velocity the shear lubrication acts on: that of the two
// surfaces at the gap (with the rotations; frame invariant), or the paper's
// printed (I - nn)(v_i - v_j) of the centres.
enum class ShearVelocity : int { Surface = 0, Centre = 1 };
// What h_min and h_max are: lengths, or multiples of each pair's
// harmonic-mean diameter 2 d_i d_j / (d_i + d_j).
enum class GapScale : int { Absolute = 0, PairDiameter = 1 };

// A pair's h_min or h_max, from the pair_coeff value and the radii.
inline double pair_gap_length(double value, double ai, double aj, GapScale scale)
{
  return scale == GapScale::Absolute ? value : value * 4.0 * ai * aj / (ai + aj);
}

// The centre distance at and beyond which a pair feels nothing (the
// neighbour cut-off): a_i + a_j + its h_max, from the pair_coeff value.
inline double pair_cutoff(double hmax_value, double ai, double aj, GapScale scale)
{
  return ai + aj + pair_gap_length(hmax_value, ai, aj, scale);
}

/* Which of the regimes of pair_forces() a pair at squared centre distance
   rsq is in: touching (h < 0), within h_min (the resistances and the
   repulsion of h_min), within h_max, or beyond the cut-off, from the
   pair_coeff values of h_min and h_max.  By squared distances, as the
   pair style orders its neighbours by it after each rebuild.            */
enum GapKind : int { TOUCHING = 0, WITHIN_HMIN = 1, WITHIN_HMAX = 2, BEYOND = 3 };
inline int gap_kind(double rsq, double ai, double aj, double hmin_value, double hmax_value,
                    GapScale scale)
{
  const double radsum = ai + aj, near = radsum + pair_gap_length(hmin_value, ai, aj, scale),
               far = pair_cutoff(hmax_value, ai, aj, scale);
  return (rsq >= radsum * radsum) + (rsq > near * near) + (rsq >= far * far);
}

static constexpr double PI = 3.14159265358979323846;

/* ---- the vocabulary, for T = double (lubcontact_batch.h: T = Batch) ---- */

template <class T> inline T all(double s)
{
  return T{} + s;
}
inline double select(bool m, double a, double b)
{
  return m ? a : b;
}
inline bool any(bool m)
{
  return m;
}
inline double sqrt(double a)
{
  return std::sqrt(a);
}
inline std::uint64_t bits_of(double a)
{
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  return bits;
}
inline double double_of(std::uint64_t bits)
{
  double a;
  std::memcpy(&a, &bits, sizeof a);
  return a;
}
// where m, a; elsewhere 0
template <class T, class M> inline T where(M m, T a)
{
  return select(m, a, all<T>(0.0));
}

/* ---- lubrication resistance series, written from one sphere's side ----
   (the forms of docs/pair_lubcontact.rst; pair_resistance() below is their
   symmetric mean, rearranged for speed, and the unit tests compare the two)
   a: radius of that sphere, beta = a_other / a, xi = h_eff / a,
   L = ln(1/xi).  The squeeze and shear series carry a length, the pump
   series is dimensionless (it multiplies pi eta d^3).                      */

inline double squeeze_series(double a, double beta, double xi, double L)
{
  const double b1 = 1.0 + beta;
  const double b2 = beta * beta;
  return a *
      (b2 / (b1 * b1) / xi + (1.0 + 7.0 * beta + b2) / (5.0 * b1 * b1 * b1) * L +
       (1.0 + 18.0 * beta - 29.0 * b2 + 18.0 * b2 * beta + b2 * b2) / (21.0 * b1 * b1 * b1 * b1) *
           xi * L);
}

inline double shear_series(double a, double beta, double xi, double L)
{
  const double b1 = 1.0 + beta;
  const double b2 = beta * beta;
  return a *
      (4.0 * beta * (2.0 + beta + 2.0 * b2) / (15.0 * b1 * b1 * b1) * L +
       4.0 * (16.0 - 45.0 * beta + 58.0 * b2 - 45.0 * b2 * beta + 16.0 * b2 * b2) /
           (375.0 * b1 * b1 * b1 * b1) * xi * L);
}

// Ness & Sun's pump series (Kim & Karrila eq. 9.25 form), with the '+' and
// the (1+beta)^3 the printed paper lost.
inline double pump_series_seed(double beta, double xi, double L)
{
  const double b1 = 1.0 + beta;
  const double b2 = beta * beta;
  return beta * (4.0 + beta) / (10.0 * b1 * b1) * L +
      (32.0 - 33.0 * beta + 83.0 * b2 + 43.0 * b2 * beta) / (250.0 * b1 * b1 * b1) * xi * L;
}

// Kim & Karrila eq. 9.27 form, the one LAMMPS's lubricate/poly uses since 2016.
inline double pump_series_kim_karrila(double beta, double xi, double L)
{
  const double b1 = 1.0 + beta;
  return 2.0 * beta / (5.0 * b1) * L +
      2.0 * (8.0 + 6.0 * beta + 33.0 * beta * beta) / (125.0 * b1 * b1) * xi * L;
}

/* Symmetrised resistances of one pair.  The O(ln) terms differ when written
   from sphere i's or sphere j's side, so each coefficient is the mean of the
   two sides; it is then the same whichever sphere a neighbour list calls i,
   and the forces are exactly equal and opposite.  For equal spheres this is
   the one-sided series.
     F_i      = -6 pi eta [ squeeze (dv.n) n + shear (I - nn) dv ]
     T_i,pump = -pi eta pump (I - nn)(w_i - w_j) = -T_j,pump              */
template <class T> struct ResistanceOf {
  T squeeze{};    // length
  T shear{};      // length
  T pump{};       // length^3
};
using Resistance = ResistanceOf<double>;

/* That mean, multiplied out in the two radii a_1 <= a_2 (s = a_1 + a_2,
   L_k = ln(a_k / h)), is a few h-independent coefficients:
     squeeze = c_sq / h + c_sq1 L_a + c_sq2 L_b + c_sqh h (L_a + L_b)
     shear   = (c_sh + c_shh h) (L_a + L_b)
     pump    = (c_pu1 + c_pu1h h) L_1 + (c_pu2 + c_pu2h h) L_2
   with L_a, L_b = L_1, L_2 for the paper's series; for Jeffrey & Onishi's
   both are L_m = ln(s / (2 h)) and c_sq1 = c_sq2, since then each series
   is the same from either sphere's side (a_i g(beta) = a_j g(1/beta)).
   So a pair costs one logarithm and one division.  The radii are put in a
   fixed order first, so swapping i and j gives bitwise the same numbers.
   The unit tests hold these to the one-sided series above and to Jeffrey &
   Onishi's forms.                                                         */
struct ResistanceCoefficients {
  double a1 = -1.0, a2 = -1.0;    // the radii they belong to (a1 <= a2)
  PumpForm form = PumpForm::Seed;
  Series series = Series::JeffreyOnishi;
  double log_a1 = 0.0, log_a2 = 0.0, log_mean = 0.0;    // ln a1, ln a2, ln(s / 2)
  double sq = 0.0, sq1 = 0.0, sq2 = 0.0, sqh = 0.0;
  double sh = 0.0, shh = 0.0;
  double pu1 = 0.0, pu1h = 0.0, pu2 = 0.0, pu2h = 0.0;
};

/* ---- 3-vectors, of doubles or of batches ---- */
template <class T> struct Vec3Of {
  T x, y, z;
  static Vec3Of load(const double *p) { return {p[0], p[1], p[2]}; }
};
using Vec3 = Vec3Of<double>;

inline void store3(double *p, const Vec3 &a)
{
  p[0] = a.x;
  p[1] = a.y;
  p[2] = a.z;
}
template <class T> inline Vec3Of<T> operator+(const Vec3Of<T> &a, const Vec3Of<T> &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> inline Vec3Of<T> operator-(const Vec3Of<T> &a, const Vec3Of<T> &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
// s: a double, or a T
template <class S, class T> inline Vec3Of<T> operator*(const S &s, const Vec3Of<T> &a)
{
  return {s * a.x, s * a.y, s * a.z};
}
template <class T> inline T dot(const Vec3Of<T> &a, const Vec3Of<T> &b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> inline Vec3Of<T> cross(const Vec3Of<T> &a, const Vec3Of<T> &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T, class M> inline Vec3Of<T> where(M m, const Vec3Of<T> &a)
{
  return {where(m, a.x), where(m, a.y), where(m, a.z)};
}
// no component is infinite or NaN
inline bool all_finite(const Vec3 &a)
{
  return std::isfinite(a.x + a.y + a.z);
}

/* Natural logarithm of a positive, normal, finite x, inlined into the pair
   loop (a call to libm costs more than the arithmetic).  x = 2^e m with m in
   [sqrt(1/2), sqrt(2)) taken from the bits, then ln m = 2 atanh(s) with
   s = (m - 1)/(m + 1), |s| < 0.172, summed to s^21: within 4e-16 (relative,
   or absolute below 1) of std::log, as the unit tests check.  The exponent
   is kept biased by 1024 and made a double through the mantissa of 2^52,
   which needs neither an arithmetic shift nor an integer conversion, so the
   same steps serve a Batch.                                               */
template <class T> inline T log_positive(T x)
{
  const auto bits = bits_of(x);
  const std::uint64_t bias = UINT64_C(1024) << 52;
  // e + 1024 in the exponent field, e chosen so that m = x 2^-e lies in [sqrt(1/2), sqrt(2))
  const auto biased = bits - UINT64_C(0x3fe6a09e667f3bcd) + bias;
  const auto e_field = biased & UINT64_C(0xfff0000000000000);
  const T m = double_of(bits - e_field + bias);
  const T e =
      double_of((biased >> 52) | UINT64_C(0x4330000000000000)) - (4503599627370496.0 + 1024.0);
  const T s = (m - 1.0) / (m + 1.0);
  const T z = s * s;
  // the Horner nest reads best as a staircase
  // clang-format off
  const T series = 2.0 +
      z * (2.0 / 3 +
           z * (2.0 / 5 +
                z * (2.0 / 7 +
                     z * (2.0 / 9 +
                          z * (2.0 / 11 +
                               z * (2.0 / 13 +
                                    z * (2.0 / 15 +
                                         z * (2.0 / 17 + z * (2.0 / 19 + z * (2.0 / 21))))))))));
  // clang-format on
  return e * 0.69314718055994530942 + s * series;
}

inline ResistanceCoefficients resistance_coefficients(double ai, double aj, PumpForm form,
                                                      Series series)
{
  ResistanceCoefficients c;
  const double a1 = (ai < aj) ? ai : aj, a2 = (ai < aj) ? aj : ai;
  c.a1 = a1;
  c.a2 = a2;
  c.form = form;
  c.series = series;
  const double p = a1 * a2, q = a1 * a1 + a2 * a2;
  const double s_inv = 1.0 / (a1 + a2);
  const double s2_inv = s_inv * s_inv, s3_inv = s2_inv * s_inv, s4_inv = s2_inv * s2_inv;
  // the pair loop recomputes these whenever a type pair's radii change (one
  // type with several sizes): the inlined logarithm
  c.log_a1 = log_positive(a1);
  c.log_a2 = log_positive(a2);
  c.log_mean = log_positive(0.5 * (a1 + a2));

  // squeeze: a1^2 a2^2 / (s^2 h) + P2 (a1^2 L1 + a2^2 L2) / (10 s^3) + P4 h (L1 + L2) / (42 s^4)
  const double p2 = q + 7.0 * p;
  const double p4 = q * q + 18.0 * p * q - 31.0 * p * p;
  // (Jeffrey & Onishi: the O(ln) term a1 a2 P2 L_m / (5 s^3), the same from both sides)
  c.sq = p * p * s2_inv;
  c.sq1 = 0.1 * p2 * (series == Series::Paper ? a1 * a1 : p) * s3_inv;
  c.sq2 = 0.1 * p2 * (series == Series::Paper ? a2 * a2 : p) * s3_inv;
  c.sqh = p4 * s4_inv / 42.0;

  // shear: 2 a1 a2 (2 q + p) (L1 + L2) / (15 s^3) + 2 P4' h (L1 + L2) / (375 s^4)
  const double p4_shear = 16.0 * q * q - 45.0 * p * q + 26.0 * p * p;
  c.sh = (2.0 / 15.0) * p * (2.0 * q + p) * s3_inv;
  c.shh = (2.0 / 375.0) * p4_shear * s4_inv;

  // pump: the mean of the two sides' series, each times its d_k^3
  if (form == PumpForm::Seed) {
    c.pu1 = 0.4 * a1 * a1 * a1 * a2 * (4.0 * a1 + a2) * s2_inv;
    c.pu2 = 0.4 * a2 * a2 * a2 * a1 * (4.0 * a2 + a1) * s2_inv;
    c.pu1h = 0.016 * a1 * a1 * s3_inv *
        (((32.0 * a1 - 33.0 * a2) * a1 + 83.0 * a2 * a2) * a1 + 43.0 * a2 * a2 * a2);
    c.pu2h = 0.016 * a2 * a2 * s3_inv *
        (((32.0 * a2 - 33.0 * a1) * a2 + 83.0 * a1 * a1) * a2 + 43.0 * a1 * a1 * a1);
  } else {
    c.pu1 = 1.6 * a1 * a1 * a1 * a2 * s_inv;
    c.pu2 = 1.6 * a2 * a2 * a2 * a1 * s_inv;
    c.pu1h = 0.064 * a1 * a1 * s2_inv * (8.0 * a1 * a1 + 6.0 * p + 33.0 * a2 * a2);
    c.pu2h = 0.064 * a2 * a2 * s2_inv * (8.0 * a2 * a2 + 6.0 * p + 33.0 * a1 * a1);
  }
  return c;
}

// The resistances at gap h_eff from the coefficients of the pair's radii
// (h_inv = 1 / h_eff, which a caller may have from a division it shares).
template <class T>
inline ResistanceOf<T> evaluate_resistance(const ResistanceCoefficients &c, T h_eff, T h_inv,
                                           Lubrication level)
{
  ResistanceOf<T> r;
  if (level == Lubrication::None) return r;
  const T h = h_eff;
  const T log_h = log_positive(h_eff);
  const T l1 = c.log_a1 - log_h, l2 = c.log_a2 - log_h;    // L_1, L_2
  const bool one_log = (c.series == Series::JeffreyOnishi);
  const T la = one_log ? c.log_mean - log_h : l1, lb = one_log ? la : l2;
  r.squeeze = c.sq * h_inv + c.sq1 * la + c.sq2 * lb + c.sqh * h * (la + lb);
  if (level == Lubrication::Squeeze) return r;
  r.shear = (c.sh + c.shh * h) * (la + lb);
  r.pump = (c.pu1 + c.pu1h * h) * l1 + (c.pu2 + c.pu2h * h) * l2;
  return r;
}

inline Resistance evaluate_resistance(const ResistanceCoefficients &c, double h_eff,
                                      Lubrication level)
{
  return evaluate_resistance(c, h_eff, 1.0 / h_eff, level);
}

inline Resistance pair_resistance(double ai, double aj, double h_eff, Lubrication level,
                                  PumpForm form, Series series)
{
  return evaluate_resistance(resistance_coefficients(ai, aj, form, series), h_eff, level);
}

/* ---- kinematics and frictional contact ---- */

inline double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline void cross3(const double a[3], const double b[3], double c[3])
{
  store3(c, cross(Vec3::load(a), Vec3::load(b)));
}

/* Tangential relative velocity of the two surfaces at the gap (i relative
   to j), n the unit vector from j to i, wsum = a_i w_i + a_j w_j:
     dv_t = (I - nn)(v_i - v_j) - (a_i w_i + a_j w_j) x n
   A pair rotating rigidly with rate W has dv_t = h W x n, i.e. O(h).       */
template <class T>
inline Vec3Of<T> surface_tangential_velocity(const Vec3Of<T> &vr, const Vec3Of<T> &n,
                                             const Vec3Of<T> &wsum)
{
  return vr - dot(vr, n) * n - cross(wsum, n);
}

inline void surface_tangential_velocity(const double vr[3], const double n[3], const double wi[3],
                                        const double wj[3], double ai, double aj, double dvt[3])
{
  store3(dvt,
         surface_tangential_velocity(Vec3::load(vr), Vec3::load(n),
                                     ai * Vec3::load(wi) + aj * Vec3::load(wj)));
}

// Keep the history in the current tangent plane without changing its length.
// The plane turns little per step, so the length-restoring factor
// sqrt(|u|^2 / (|u|^2 - (u.n)^2)) is nearly always taken from its series
// (error below 1e-15 when x = (u.n)^2/|u|^2 < 1e-5), saving a sqrt and a
// division on the common path.  A zero u stays zero; a u along n has
// nothing in the plane and is left at its projection.
template <class T> inline void rotate_history_into_plane(Vec3Of<T> &u, const Vec3Of<T> &n)
{
  const T before = dot(u, u);
  const T un = dot(u, n);
  u = u - un * n;
  const T x = un * un / select(before > 0.0, before, all<T>(1.0));
  T scale = 1.0 + x * (0.5 + 0.375 * x);
  const auto exact = x >= 1e-5;
  if (any(exact)) scale = select(exact, select(x < 1.0, sqrt(1.0 / (1.0 - x)), all<T>(1.0)), scale);
  u = scale * u;
}

inline void rotate_history_into_plane(double u[3], const double n[3])
{
  Vec3 w = Vec3::load(u);
  rotate_history_into_plane(w, Vec3::load(n));
  store3(u, w);
}

/* Tangential spring F_t = -k_t u, capped at mu |F_n|.  When the cap binds
   the pair slides and u is rescaled so that -k_t u equals the capped force.
   Returns where it slides.                                                 */
template <class T>
inline auto tangential_contact_force(double kt, double mu, T fn_mag, Vec3Of<T> &u, Vec3Of<T> &ft)
    -> decltype(fn_mag > fn_mag)
{
  ft = (-kt) * u;
  const T ft_sq = dot(ft, ft);
  const T cap = mu * fn_mag;
  const auto sliding = ft_sq > cap * cap;
  if (any(sliding)) {    // (sticking needs no sqrt)
    const T scale = select(sliding, cap / sqrt(ft_sq), all<T>(1.0));
    ft = scale * ft;
    u = scale * u;
  }
  return sliding;
}

inline bool tangential_contact_force(double kt, double mu, double fn_mag, double u[3], double ft[3])
{
  Vec3 w = Vec3::load(u), f;
  const bool sliding = tangential_contact_force(kt, mu, fn_mag, w, f);
  store3(u, w);
  store3(ft, f);
  return sliding;
}

// Elastic energy stored in the two springs of one contact.
inline double contact_energy(double kn, double kt, double delta, const Vec3 &u)
{
  return 0.5 * kn * delta * delta + 0.5 * kt * dot(u, u);
}

inline double contact_energy(double kn, double kt, double delta, const double u[3])
{
  return contact_energy(kn, kt, delta, Vec3::load(u));
}

/* ---- short-range repulsion (Fredrickson-type brush) ---- */

// Magnitude of F_r = k (1/h_eff)^(5/4) n, without pow().
template <class T> inline T repulsion_force(double k, T h_eff)
{
  return k / (h_eff * sqrt(sqrt(h_eff)));
}

/* ---- explicit integration limit ----
   Largest stable step of a central-difference (velocity-Verlet) update of a
   damped oscillator m x'' + c x' + k x = 0:
     dt_c = (2/omega)(sqrt(1 + zeta^2) - zeta),  omega^2 = k/m, zeta = c/(2 m omega)
   which is 2/omega without damping and 2m/c when damping dominates.        */
inline double critical_timestep(double mass, double stiffness, double damping)
{
  if (stiffness <= 0.0) return (damping > 0.0) ? 2.0 * mass / damping : INFINITY;
  const double omega = std::sqrt(stiffness / mass);
  const double zeta = damping / (2.0 * mass * omega);
  // written as 2/(omega (sqrt(1+zeta^2) + zeta)) to avoid cancellation
  return 2.0 / (omega * (std::sqrt(1.0 + zeta * zeta) + zeta));
}

/* lubricate/poly (LAMMPS COLLOID) turns spins into the frame of the imposed
   flow by adding half the box's tilt rates, 0.5 (h_rate[3], -h_rate[4],
   h_rate[5]), where minus the flow's spin is that over the box lengths
   (yz, xz: L_z; xy: L_y).  Its shear lubrication therefore sees each spin
   offset by the difference, and under shear drives the spheres towards L_y
   times the flow's spin.  That offset, for comparisons with that code.   */
inline Vec3 legacy_spin_offset(const double h_rate[6], double ly, double lz)
{
  return {0.5 * h_rate[3] * (1.0 - 1.0 / lz), -0.5 * h_rate[4] * (1.0 - 1.0 / lz),
          0.5 * h_rate[5] * (1.0 - 1.0 / ly)};
}

/* ---- one pair, whole ---- */

// The coefficients of a type pair, as pair_forces() reads them.  Their
// names, order, ranges and mixing: one row each in lubcontact_coefficients.h.
struct PairCoefficients {
  double eta, hmin, hmax, kn, kt, mu, krep;
};

// What pair_forces() reads of a type pair whose spheres have radii ai, aj.
struct PairModel {
  PairCoefficients coeff;
  double ai = -1.0, aj = -1.0;                      // no radius matches before the first set_radii
  double hmin = 0.0, hmax = 0.0, inv_hmin = 0.0;    // of these radii (set_gap_lengths)
  double six_pi_eta, pi_eta;
  double overlap_max;    // deepest overlap allowed
  ResistanceCoefficients resistance;
};

// The settings of the whole force pass.
struct PairStep {
  Lubrication level;
  PumpForm form;
  Series series;
  ShearVelocity shear_velocity;
  bool lubricate_overlaps;    // overlapping pairs feel the lubrication at h_min (else none)
  // added to both spheres' spins in the shear lubrication's surface velocity:
  // zero, or the defect of lubricate/poly that pair_style keyword
  // legacy_spin_offset reproduces (legacy_spin_offset() below)
  Vec3 lubrication_spin_offset;
  double overlap_limit;    // fraction of the smaller diameter
  double dt;               // for the history's increment
  bool update_history;     // false while LAMMPS sets up a run (and in single())
  GapScale gap_scale;
};

// The pair style's defaults (docs/pair_lubcontact.rst, Default), outside a run:
// no timestep, no history increments.
inline PairStep default_pair_step()
{
  return {Lubrication::Full,
          PumpForm::Seed,
          Series::JeffreyOnishi,
          ShearVelocity::Surface,
          true,
          {0.0, 0.0, 0.0},
          0.1,
          0.0,
          false,
          GapScale::Absolute};
}

// The pair's h_min and h_max, from the coefficients and the radii.
inline void set_gap_lengths(PairModel &m, const PairStep &step)
{
  m.hmin = pair_gap_length(m.coeff.hmin, m.ai, m.aj, step.gap_scale);
  m.hmax = pair_gap_length(m.coeff.hmax, m.ai, m.aj, step.gap_scale);
  m.inv_hmin = 1.0 / m.hmin;
}

// The model's coefficients (set each pass: fix adapt may change them) ...
inline void set_coefficients(PairModel &m, const PairCoefficients &c, const PairStep &step)
{
  m.coeff = c;
  m.six_pi_eta = 6.0 * PI * c.eta;
  m.pi_eta = PI * c.eta;
  m.overlap_max = step.overlap_limit * 2.0 * (m.ai < m.aj ? m.ai : m.aj);
  // recomputed at set_radii for another form or series (pair_style given again)
  if (m.resistance.form != step.form || m.resistance.series != step.series) m.ai = m.aj = -1.0;
  if (m.ai > 0.0) set_gap_lengths(m, step);
}

// ... and its radii; the resistance coefficients only change with them.
inline void set_radii(PairModel &m, double ai, double aj, const PairStep &step)
{
  if (ai == m.ai && aj == m.aj) return;
  m.ai = ai;
  m.aj = aj;
  m.resistance = resistance_coefficients(ai, aj, step.form, step.series);
  m.overlap_max = step.overlap_limit * 2.0 * (ai < aj ? ai : aj);
  set_gap_lengths(m, step);
}

// What a pair brings: x_i - x_j and its squared length, v_i - v_j,
// a_i w_i + a_j w_j, w_i - w_j and the tangential history.
template <class T> struct PairState {
  Vec3Of<T> del;
  T rsq;
  Vec3Of<T> vr, wsum, dw, history;
};

// What it gives, as force on i (minus it on j), with its parts.
template <class T> struct PairResult {
  using Mask = decltype(T{} < T{});
  T h;                 // the surface gap (negative when overlapping)
  Vec3Of<T> n;         // unit vector from j to i
  T vn;                // dh/dt
  Vec3Of<T> dvt;       // tangential relative velocity of the surfaces
  T flub_n;            // squeeze force along n
  Vec3Of<T> flub_t;    // shear force
  T fc_n;              // contact normal force along n
  Vec3Of<T> fc_t;      // contact tangential force
  T frep;              // repulsion along n
  Vec3Of<T> force, torque_i, torque_j;
  Vec3Of<T> history;    // the new tangential history (zero where not touching)
  Mask contact;         // h < 0
  Mask too_deep;        // an overlap beyond overlap_max: the run must stop
};

/* Lubrication (squeeze along n, shear on the surface velocity, pump couple),
   regularised at h_min; contact (linear springs, Coulomb cap, history kept
   in the tangent plane); repulsion, regularised like the lubrication.  The
   step's series, shear_velocity, lubricate_overlaps and spin offset are the
   pair style's alternatives for comparisons.
   Inlined always: a call would pass its many registers through memory.   */
template <class T>
LUBCONTACT_ALWAYS_INLINE PairResult<T> pair_forces(const PairState<T> &p, const PairModel &m,
                                                   const PairStep &step)
{
  const PairCoefficients &c = m.coeff;
  PairResult<T> out;
  const T r = sqrt(p.rsq);
  const T h = r - (m.ai + m.aj);
  out.h = h;
  const auto lubricated = h > m.hmin;    // else (every contact) the resistances at h_min
  // one division gives 1/r and, where lubricated, 1/h
  const T inv = 1.0 / select(lubricated, r * h, r);
  const T rinv = select(lubricated, h * inv, inv);
  const T h_eff = select(lubricated, h, all<T>(m.hmin));
  const T h_inv = select(lubricated, r * inv, all<T>(m.inv_hmin));
  const Vec3Of<T> n = rinv * p.del;
  out.n = n;
  out.vn = dot(p.vr, n);
  out.dvt = surface_tangential_velocity(p.vr, n, p.wsum);

  ResistanceOf<T> res = evaluate_resistance(m.resistance, h_eff, h_inv, step.level);
  out.contact = h < 0.0;
  if (!step.lubricate_overlaps) {
    const auto apart = h >= 0.0;
    res.squeeze = where(apart, res.squeeze);
    res.shear = where(apart, res.shear);
    res.pump = where(apart, res.pump);
  }
  out.flub_n = (-m.six_pi_eta) * res.squeeze * out.vn;
  Vec3Of<T> dv_shear = (step.shear_velocity == ShearVelocity::Surface) ? out.dvt
                                                                       : p.vr - out.vn * n;
  const Vec3 &spin = step.lubrication_spin_offset;
  if (spin.x != 0.0 || spin.y != 0.0 || spin.z != 0.0) {
    const Vec3Of<T> offset{all<T>(spin.x), all<T>(spin.y), all<T>(spin.z)};
    dv_shear = dv_shear - cross((m.ai + m.aj) * offset, n);
  }
  out.flub_t = ((-m.six_pi_eta) * res.shear) * dv_shear;

  out.too_deep = out.contact && (-h > m.overlap_max);
  const T zero = all<T>(0.0);
  out.fc_n = zero;
  out.fc_t = out.history = {zero, zero, zero};
  if (any(out.contact)) {
    const T fc_n = c.kn * -h;
    Vec3Of<T> u = p.history, fc_t;
    if (step.update_history) {
      rotate_history_into_plane(u, n);
      u = u + step.dt * out.dvt;
    }
    tangential_contact_force(c.kt, c.mu, fc_n, u, fc_t);
    out.fc_n = where(out.contact, fc_n);
    out.fc_t = where(out.contact, fc_t);
    out.history = where(out.contact, u);
  }
  out.frep = (c.krep > 0.0) ? repulsion_force(c.krep, h_eff) : zero;

  const Vec3Of<T> ftan = out.flub_t + out.fc_t;
  out.force = (out.flub_n + out.fc_n + out.frep) * n + ftan;
  // torques: lever arm of the tangential forces, plus the pump couple
  const Vec3Of<T> nxft = cross(n, ftan);
  Vec3Of<T> pump{zero, zero, zero};
  if (step.level == Lubrication::Full) pump = ((-m.pi_eta) * res.pump) * (p.dw - dot(p.dw, n) * n);
  out.torque_i = pump - m.ai * nxft;
  out.torque_j = (-1.0) * (pump + m.aj * nxft);
  return out;
}

}    // namespace LubContact

#endif
