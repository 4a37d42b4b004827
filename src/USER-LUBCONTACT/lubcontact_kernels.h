/* -*- c++ -*- ----------------------------------------------------------
   LubContact: pair physics of one sphere pair, as pure functions.

   Nothing here knows about neighbour lists, communication or LAMMPS;
   parameters and per-pair scalars go in, forces come out.  The pair style,
   its single() and the unit tests all call these same functions.
   Equations: docs/pair_lubcontact.rst (dimensionally consistent forms of
   Ness & Sun's lubrication resistances, Jeffrey & Onishi 1984).
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_KERNELS_H
#define LUBCONTACT_KERNELS_H

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

/* The functions below are compiled once per instruction set the package
   builds its pair loop for (pair_lubcontact_avx2.cpp defines this as avx2);
   the inline namespace gives each build its own symbols, so the linker never
   hands AVX2 code to the generic loop.  The data types are shared.        */
#ifndef LUBCONTACT_ISA
#define LUBCONTACT_ISA generic
#endif

namespace LubContact {

enum class Lubrication : int { None = 0, Squeeze = 1, Full = 2 };
enum class PumpForm : int { Seed = 0, KimKarrila = 1 };

static constexpr double PI = 3.14159265358979323846;

inline namespace LUBCONTACT_ISA {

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
  return a * (b2 / (b1 * b1) / xi + (1.0 + 7.0 * beta + b2) / (5.0 * b1 * b1 * b1) * L +
              (1.0 + 18.0 * beta - 29.0 * b2 + 18.0 * b2 * beta + b2 * b2) /
                  (21.0 * b1 * b1 * b1 * b1) * xi * L);
}

inline double shear_series(double a, double beta, double xi, double L)
{
  const double b1 = 1.0 + beta;
  const double b2 = beta * beta;
  return a * (4.0 * beta * (2.0 + beta + 2.0 * b2) / (15.0 * b1 * b1 * b1) * L +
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

}    // namespace LUBCONTACT_ISA

/* Symmetrised resistances of one pair.  The O(ln) terms differ when written
   from sphere i's or sphere j's side, so each coefficient is the mean of the
   two sides; it is then the same whichever sphere a neighbour list calls i,
   and the forces are exactly equal and opposite.  For equal spheres this is
   the one-sided series.
     F_i      = -6 pi eta [ squeeze (dv.n) n + shear (I - nn) dv ]
     T_i,pump = -pi eta pump (I - nn)(w_i - w_j) = -T_j,pump              */
struct Resistance {
  double squeeze = 0.0;    // length
  double shear = 0.0;      // length
  double pump = 0.0;       // length^3
};

/* That mean, multiplied out in the two radii a_1 <= a_2 (s = a_1 + a_2,
   L_k = ln(a_k / h)), is a few h-independent coefficients:
     squeeze = c_sq / h + c_sq1 L_1 + c_sq2 L_2 + c_sqh h (L_1 + L_2)
     shear   = (c_sh + c_shh h) (L_1 + L_2)
     pump    = (c_pu1 + c_pu1h h) L_1 + (c_pu2 + c_pu2h h) L_2
   so a pair costs one logarithm and one division.  The radii are put in a
   fixed order first, so swapping i and j gives bitwise the same numbers.
   The unit tests hold these to the one-sided series above.               */
struct ResistanceCoefficients {
  double a1 = -1.0, a2 = -1.0;    // the radii they belong to (a1 <= a2)
  PumpForm form = PumpForm::Seed;
  double log_p = 0.0, l_diff = 0.0;    // ln(a1 a2), ln(a1 / a2)
  double sq = 0.0, sq1 = 0.0, sq2 = 0.0, sqh = 0.0;
  double sh = 0.0, shh = 0.0;
  double pu1 = 0.0, pu1h = 0.0, pu2 = 0.0, pu2h = 0.0;
};

/* ---- 3-vectors ----
   The pair loop is written once against this small interface; Vec3 is plain
   doubles, and lubcontact_vec3_avx2.h gives the same operations on AVX2
   registers.  V::load and store3 touch exactly three doubles.            */
struct Vec3 {
  double x, y, z;
  static Vec3 load(const double *p) { return {p[0], p[1], p[2]}; }
};

// The generic forms below take 3-vector types (Vec3, Vec3Avx2), never arrays,
// which go to their double[3] forms.
template <class V> using IfVec3 = typename std::enable_if<std::is_class<V>::value, int>::type;

inline namespace LUBCONTACT_ISA {

inline void store3(double *p, const Vec3 &a)
{
  p[0] = a.x;
  p[1] = a.y;
  p[2] = a.z;
}
inline Vec3 operator+(const Vec3 &a, const Vec3 &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(const Vec3 &a, const Vec3 &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator*(double s, const Vec3 &a)
{
  return {s * a.x, s * a.y, s * a.z};
}
inline double dot(const Vec3 &a, const Vec3 &b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
// no component is infinite or NaN
inline bool all_finite(const Vec3 &a)
{
  return std::isfinite(a.x + a.y + a.z);
}
inline Vec3 cross(const Vec3 &a, const Vec3 &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/* Natural logarithm of a positive, normal, finite x, inlined into the pair
   loop (a call to libm costs more than the arithmetic).  x = 2^e m with m in
   [sqrt(1/2), sqrt(2)) taken from the bits, then ln m = 2 atanh(s) with
   s = (m - 1)/(m + 1), |s| < 0.172, summed to s^21: within 4e-16 (relative,
   or absolute below 1) of std::log, as the unit tests check.              */
inline double log_positive(double x)
{
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  // e = exponent of x / sqrt(1/2), so that m = x 2^-e lands in [sqrt(1/2), sqrt(2))
  const std::int64_t e =
      static_cast<std::int64_t>(bits - UINT64_C(0x3fe6a09e667f3bcd)) >> 52;
  const std::uint64_t mbits = bits - (static_cast<std::uint64_t>(e) << 52);
  double m;
  std::memcpy(&m, &mbits, sizeof m);
  const double s = (m - 1.0) / (m + 1.0);
  const double z = s * s;
  const double series = 2.0 +
      z * (2.0 / 3 +
           z * (2.0 / 5 +
                z * (2.0 / 7 +
                     z * (2.0 / 9 +
                          z * (2.0 / 11 +
                               z * (2.0 / 13 +
                                    z * (2.0 / 15 +
                                         z * (2.0 / 17 + z * (2.0 / 19 + z * (2.0 / 21))))))))));
  return static_cast<double>(e) * 0.69314718055994530942 + s * series;
}

inline ResistanceCoefficients resistance_coefficients(double ai, double aj, PumpForm form)
{
  ResistanceCoefficients c;
  const double a1 = (ai < aj) ? ai : aj, a2 = (ai < aj) ? aj : ai;
  c.a1 = a1;
  c.a2 = a2;
  c.form = form;
  const double p = a1 * a2, q = a1 * a1 + a2 * a2;
  const double s_inv = 1.0 / (a1 + a2);
  const double s2_inv = s_inv * s_inv, s3_inv = s2_inv * s_inv, s4_inv = s2_inv * s2_inv;
  // the pair loop recomputes these whenever a type pair's radii change (one
  // type with several sizes): the inlined logarithm, and no division for l_diff
  const double log_a1 = log_positive(a1), log_a2 = log_positive(a2);
  c.log_p = log_a1 + log_a2;
  c.l_diff = log_a1 - log_a2;

  // squeeze: a1^2 a2^2 / (s^2 h) + P2 (a1^2 L1 + a2^2 L2) / (10 s^3) + P4 h (L1 + L2) / (42 s^4)
  const double p2 = q + 7.0 * p;
  const double p4 = q * q + 18.0 * p * q - 31.0 * p * p;
  c.sq = p * p * s2_inv;
  c.sq1 = 0.1 * p2 * a1 * a1 * s3_inv;
  c.sq2 = 0.1 * p2 * a2 * a2 * s3_inv;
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
inline Resistance evaluate_resistance(const ResistanceCoefficients &c, double h_eff, double h_inv,
                                      Lubrication level)
{
  Resistance r;
  if (level == Lubrication::None) return r;
  const double h = h_eff;
  const double l_sum = c.log_p - 2.0 * log_positive(h_eff);    // L_1 + L_2
  const double l1 = 0.5 * (l_sum + c.l_diff), l2 = 0.5 * (l_sum - c.l_diff);
  r.squeeze = c.sq * h_inv + c.sq1 * l1 + c.sq2 * l2 + c.sqh * h * l_sum;
  if (level == Lubrication::Squeeze) return r;
  r.shear = (c.sh + c.shh * h) * l_sum;
  r.pump = (c.pu1 + c.pu1h * h) * l1 + (c.pu2 + c.pu2h * h) * l2;
  return r;
}

inline Resistance evaluate_resistance(const ResistanceCoefficients &c, double h_eff,
                                      Lubrication level)
{
  return evaluate_resistance(c, h_eff, 1.0 / h_eff, level);
}

inline Resistance pair_resistance(double ai, double aj, double h_eff, Lubrication level,
                                  PumpForm form)
{
  return evaluate_resistance(resistance_coefficients(ai, aj, form), h_eff, level);
}

/* ---- kinematics and frictional contact ----
   Each is written once for any 3-vector type V (Vec3, or the AVX2 one),
   with a double[3] form for single() and the tests.                       */

inline double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline void cross3(const double a[3], const double b[3], double c[3])
{
  store3(c, cross(Vec3::load(a), Vec3::load(b)));
}

/* Tangential relative velocity of the two surfaces at the gap (i relative
   to j), n the unit vector from j to i:
     dv_t = (I - nn)(v_i - v_j) - (a_i w_i + a_j w_j) x n
   A pair rotating rigidly with rate W has dv_t = h W x n, i.e. O(h).       */
template <class V, IfVec3<V> = 0>
inline V surface_tangential_velocity(const V &vr, const V &n, const V &wi, const V &wj, double ai,
                                     double aj)
{
  return vr - dot(vr, n) * n - cross(ai * wi + aj * wj, n);
}

inline void surface_tangential_velocity(const double vr[3], const double n[3],
                                        const double wi[3], const double wj[3], double ai,
                                        double aj, double dvt[3])
{
  store3(dvt, surface_tangential_velocity(Vec3::load(vr), Vec3::load(n), Vec3::load(wi),
                                         Vec3::load(wj), ai, aj));
}

// Keep the history in the current tangent plane without changing its length.
// The plane turns little per step, so the length-restoring factor
// sqrt(|u|^2 / (|u|^2 - (u.n)^2)) is nearly always taken from its series
// (error below 1e-15 when x = (u.n)^2/|u|^2 < 1e-5), saving a sqrt and a
// division on the common path.
template <class V, IfVec3<V> = 0> inline void rotate_history_into_plane(V &u, const V &n)
{
  const double before = dot(u, u);
  if (before == 0.0) return;
  const double un = dot(u, n);
  u = u - un * n;
  const double x = un * un / before;
  if (x >= 1.0) return;    // u was along n: nothing of it lies in the plane
  const double scale = (x < 1e-5) ? 1.0 + x * (0.5 + 0.375 * x) : std::sqrt(1.0 / (1.0 - x));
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
   Returns true while sliding.                                              */
template <class V, IfVec3<V> = 0>
inline bool tangential_contact_force(double kt, double mu, double fn_mag, V &u, V &ft)
{
  ft = (-kt) * u;
  const double ft_sq = dot(ft, ft);
  const double cap = mu * fn_mag;
  if (ft_sq <= cap * cap) return false;    // sticking: no sqrt needed
  const double scale = cap / std::sqrt(ft_sq);
  ft = scale * ft;
  u = scale * u;
  return true;
}

inline bool tangential_contact_force(double kt, double mu, double fn_mag, double u[3],
                                     double ft[3])
{
  Vec3 w = Vec3::load(u), f;
  const bool sliding = tangential_contact_force(kt, mu, fn_mag, w, f);
  store3(u, w);
  store3(ft, f);
  return sliding;
}

// Elastic energy stored in the two springs of one contact.
template <class V, IfVec3<V> = 0>
inline double contact_energy(double kn, double kt, double delta, const V &u)
{
  return 0.5 * kn * delta * delta + 0.5 * kt * dot(u, u);
}

inline double contact_energy(double kn, double kt, double delta, const double u[3])
{
  return contact_energy(kn, kt, delta, Vec3::load(u));
}

/* ---- short-range repulsion (Fredrickson-type brush) ---- */

// Magnitude of F_r = k (1/h_eff)^(5/4) n, without pow().
inline double repulsion_force(double k, double h_eff)
{
  return k / (h_eff * std::sqrt(std::sqrt(h_eff)));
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

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#endif
