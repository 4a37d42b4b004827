/* -*- c++ -*- ----------------------------------------------------------
   LubContact: four doubles in the lanes of one AVX2 register, one pair per
   lane, for the lane form of the pair loop (pair_lubcontact_avx2.cpp).

   Lanes4 carries a number of each of four pairs, Mask4 a yes/no per lane
   (all bits set or clear, as the compare instructions give it), Vec3Lanes
   a 3-vector of each in three registers.  The logarithm is log_positive()
   of lubcontact_kernels.h done lane-wise, with the same steps, so the two
   agree to the last bit or two; lane_pair_forces() is the pair physics of
   those kernels for four pairs.  Only code compiled for AVX2 includes this
   header (the AVX2 loop and its unit tests).
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_LANES_AVX2_H
#define LUBCONTACT_LANES_AVX2_H

#include "lubcontact_kernels.h"

#include <immintrin.h>
#include <initializer_list>

namespace LubContact {

struct Mask4 {
  __m256d v;
};

struct Lanes4 {
  __m256d v;
  static Lanes4 load(const double *p) { return {_mm256_load_pd(p)}; }    // 32-byte aligned
  static Lanes4 all(double s) { return {_mm256_set1_pd(s)}; }
  void store(double *p) const { _mm256_store_pd(p, v); }
};

inline namespace LUBCONTACT_ISA {

inline Lanes4 operator+(Lanes4 a, Lanes4 b) { return {_mm256_add_pd(a.v, b.v)}; }
inline Lanes4 operator-(Lanes4 a, Lanes4 b) { return {_mm256_sub_pd(a.v, b.v)}; }
inline Lanes4 operator*(Lanes4 a, Lanes4 b) { return {_mm256_mul_pd(a.v, b.v)}; }
inline Lanes4 operator/(Lanes4 a, Lanes4 b) { return {_mm256_div_pd(a.v, b.v)}; }
inline Lanes4 operator*(double s, Lanes4 a) { return {_mm256_mul_pd(_mm256_set1_pd(s), a.v)}; }
inline Lanes4 operator+(double s, Lanes4 a) { return {_mm256_add_pd(_mm256_set1_pd(s), a.v)}; }
inline Lanes4 operator-(Lanes4 a) { return {_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))}; }
inline Lanes4 sqrt(Lanes4 a) { return {_mm256_sqrt_pd(a.v)}; }

inline Mask4 operator<(Lanes4 a, Lanes4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
inline Mask4 operator>(Lanes4 a, Lanes4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline Mask4 operator>=(Lanes4 a, Lanes4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)}; }
inline Mask4 operator&&(Mask4 a, Mask4 b) { return {_mm256_and_pd(a.v, b.v)}; }
inline Mask4 operator||(Mask4 a, Mask4 b) { return {_mm256_or_pd(a.v, b.v)}; }
inline bool any(Mask4 m) { return _mm256_movemask_pd(m.v) != 0; }
inline int lanes_of(Mask4 m) { return _mm256_movemask_pd(m.v); }    // bit k: lane k
// not a finite number (NaN or infinite) in the lane
inline Mask4 non_finite(Lanes4 a)
{
  const __m256d d = _mm256_sub_pd(a.v, a.v);
  return {_mm256_cmp_pd(d, d, _CMP_UNORD_Q)};
}
// where m, a; elsewhere b
inline Lanes4 select(Mask4 m, Lanes4 a, Lanes4 b) { return {_mm256_blendv_pd(b.v, a.v, m.v)}; }
// where m, a; elsewhere 0
inline Lanes4 where(Mask4 m, Lanes4 a) { return {_mm256_and_pd(m.v, a.v)}; }

// log_positive() of lubcontact_kernels.h in each lane (AVX2 has neither a
// 64-bit arithmetic shift nor an int64 -> double conversion, so the
// exponent is kept biased by 1024 until it is turned into a double)
inline Lanes4 log_positive(Lanes4 x)
{
  const __m256i bits = _mm256_castpd_si256(x.v);
  const __m256i biased = _mm256_add_epi64(
      _mm256_sub_epi64(bits, _mm256_set1_epi64x(0x3fe6a09e667f3bcdLL)),
      _mm256_set1_epi64x(1024LL << 52));
  // e + 1024 in the exponent field's place; m = x 2^-e
  const __m256i e_field = _mm256_and_si256(biased, _mm256_set1_epi64x(0xfff0000000000000LL));
  const __m256i mbits =
      _mm256_add_epi64(_mm256_sub_epi64(bits, e_field), _mm256_set1_epi64x(1024LL << 52));
  const Lanes4 m{_mm256_castsi256_pd(mbits)};
  // e as a double: e + 1024 put into the mantissa of 2^52, then both removed
  const __m256i e_int = _mm256_or_si256(_mm256_srli_epi64(biased, 52),
                                        _mm256_set1_epi64x(0x4330000000000000LL));
  const Lanes4 e = Lanes4{_mm256_castsi256_pd(e_int)} - Lanes4::all(4503599627370496.0 + 1024.0);
  const Lanes4 one = Lanes4::all(1.0);
  const Lanes4 s = (m - one) / (m + one);
  const Lanes4 z = s * s;
  Lanes4 series = Lanes4::all(2.0 / 21);
  for (const double c : {2.0 / 19, 2.0 / 17, 2.0 / 15, 2.0 / 13, 2.0 / 11, 2.0 / 9, 2.0 / 7,
                         2.0 / 5, 2.0 / 3, 2.0})
    series = Lanes4{_mm256_fmadd_pd(z.v, series.v, _mm256_set1_pd(c))};
  return Lanes4{_mm256_fmadd_pd(e.v, _mm256_set1_pd(0.69314718055994530942), (s * series).v)};
}

// a 3-vector of each of four pairs, its components in three registers
struct Vec3Lanes {
  Lanes4 x, y, z;
};
inline Vec3Lanes operator+(const Vec3Lanes &a, const Vec3Lanes &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3Lanes operator-(const Vec3Lanes &a, const Vec3Lanes &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3Lanes operator*(Lanes4 s, const Vec3Lanes &a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3Lanes operator*(double s, const Vec3Lanes &a) { return Lanes4::all(s) * a; }
inline Lanes4 dot(const Vec3Lanes &a, const Vec3Lanes &b)
{
  return Lanes4{_mm256_fmadd_pd(a.z.v, b.z.v, _mm256_fmadd_pd(a.y.v, b.y.v, (a.x * b.x).v))};
}
inline Vec3Lanes cross(const Vec3Lanes &a, const Vec3Lanes &b)
{
  return {Lanes4{_mm256_fmsub_pd(a.y.v, b.z.v, (a.z * b.y).v)},
          Lanes4{_mm256_fmsub_pd(a.z.v, b.x.v, (a.x * b.z).v)},
          Lanes4{_mm256_fmsub_pd(a.x.v, b.y.v, (a.y * b.x).v)}};
}
inline Vec3Lanes where(Mask4 m, const Vec3Lanes &a) { return {where(m, a.x), where(m, a.y), where(m, a.z)}; }

/* Rows and lanes.  Four consecutive 32-byte aligned rows (x, y, z, w) of
   four pairs become the lanes of x, y, z (and of w, if asked), and back;
   a 4 x 4 transpose in eight shuffles.                                    */
inline Vec3Lanes rows_to_lanes(const double *p, Lanes4 *w = nullptr)
{
  const __m256d r0 = _mm256_load_pd(p), r1 = _mm256_load_pd(p + 4), r2 = _mm256_load_pd(p + 8),
                r3 = _mm256_load_pd(p + 12);
  const __m256d xz01 = _mm256_unpacklo_pd(r0, r1), yw01 = _mm256_unpackhi_pd(r0, r1);
  const __m256d xz23 = _mm256_unpacklo_pd(r2, r3), yw23 = _mm256_unpackhi_pd(r2, r3);
  if (w) w->v = _mm256_permute2f128_pd(yw01, yw23, 0x31);
  return {Lanes4{_mm256_permute2f128_pd(xz01, xz23, 0x20)},
          Lanes4{_mm256_permute2f128_pd(yw01, yw23, 0x20)},
          Lanes4{_mm256_permute2f128_pd(xz01, xz23, 0x31)}};
}

inline void lanes_to_rows(const Vec3Lanes &a, double *p, Lanes4 w = Lanes4::all(0.0))
{
  const __m256d xy02 = _mm256_unpacklo_pd(a.x.v, a.y.v), xy13 = _mm256_unpackhi_pd(a.x.v, a.y.v);
  const __m256d z02 = _mm256_unpacklo_pd(a.z.v, w.v), z13 = _mm256_unpackhi_pd(a.z.v, w.v);
  _mm256_store_pd(p, _mm256_permute2f128_pd(xy02, z02, 0x20));
  _mm256_store_pd(p + 4, _mm256_permute2f128_pd(xy13, z13, 0x20));
  _mm256_store_pd(p + 8, _mm256_permute2f128_pd(xy02, z02, 0x31));
  _mm256_store_pd(p + 12, _mm256_permute2f128_pd(xy13, z13, 0x31));
}

/* ---- the pair physics of lubcontact_kernels.h, four pairs at a time ----
   The same equations as the pair loop's one-pair form (pair_lubcontact_loop.h),
   with its branches on the gap turned into selections between lanes; the
   unit tests hold each lane to those kernels.                              */

// what four pairs of one type pair bring: x_i - x_j and its squared length,
// v_i - v_j, a_i w_i + a_j w_j, w_i - w_j and the tangential history
struct LanePairs {
  Vec3Lanes del;
  Lanes4 rsq;
  Vec3Lanes vr, wsum, dw, history;
};

// the coefficients of their type pair
struct LanePairModel {
  double ai, aj;                      // radii of sphere i and sphere j
  double hmin, six_pi_eta, pi_eta;    // regularisation gap; 6 pi eta, pi eta
  double kn, kt, mu, krep;            // contact springs, friction, repulsion (0: none)
  double overlap_max;                 // deepest overlap allowed
  double dt;                          // timestep, for the history's increment
  bool update_history;                // false while LAMMPS sets up a run
  Lubrication level;
  const ResistanceCoefficients *resistance;    // of the radii ai, aj
  Resistance at_hmin;                          // the resistances at h_min
};

struct LanePairResults {
  Vec3Lanes force;        // on i (minus it on j)
  Vec3Lanes torque_i, torque_j;
  Vec3Lanes history;      // the new tangential history (zero where not touching)
  Mask4 contact;          // h < 0
  Mask4 too_deep;         // overlap beyond overlap_max: the run must stop
  Lanes4 h;               // the gap
};

// inlined always: a call would pass its many registers through memory
__attribute__((always_inline)) inline LanePairResults lane_pair_forces(const LanePairs &p,
                                                                       const LanePairModel &m)
{
  const Lanes4 zero = Lanes4::all(0.0), one = Lanes4::all(1.0);
  const Lanes4 hmin = Lanes4::all(m.hmin);
  LanePairResults out;
  const Lanes4 r = sqrt(p.rsq);
  const Lanes4 h = r - Lanes4::all(m.ai + m.aj);
  out.h = h;
  const Mask4 lubricated = h > hmin;
  // one division gives 1/r and, where lubricated, 1/h
  const Lanes4 inv = one / select(lubricated, r * h, r);
  const Lanes4 rinv = select(lubricated, h * inv, inv);
  const Lanes4 h_inv = r * inv;
  const Lanes4 h_eff = select(lubricated, h, hmin);
  const Vec3Lanes n = rinv * p.del;
  const Lanes4 vn = dot(p.vr, n);
  // surface_tangential_velocity()
  const Vec3Lanes dvt = p.vr - vn * n - cross(p.wsum, n);

  // lubrication: evaluate_resistance() where lubricated, else at h_min
  Lanes4 squeeze = zero, shear = zero, pump = zero;
  if (m.level != Lubrication::None) {
    const ResistanceCoefficients &c = *m.resistance;
    const Lanes4 l_sum = c.log_p + (-2.0) * log_positive(h_eff);
    const Lanes4 l1 = 0.5 * (l_sum + Lanes4::all(c.l_diff));
    const Lanes4 l2 = 0.5 * (l_sum - Lanes4::all(c.l_diff));
    squeeze = select(lubricated, c.sq * h_inv + c.sq1 * l1 + c.sq2 * l2 + c.sqh * h_eff * l_sum,
                     Lanes4::all(m.at_hmin.squeeze));
    if (m.level == Lubrication::Full) {
      shear = select(lubricated, (c.sh + c.shh * h_eff) * l_sum, Lanes4::all(m.at_hmin.shear));
      pump = select(lubricated, (c.pu1 + c.pu1h * h_eff) * l1 + (c.pu2 + c.pu2h * h_eff) * l2,
                    Lanes4::all(m.at_hmin.pump));
    }
  }
  const Lanes4 flub_n = (-m.six_pi_eta) * squeeze * vn;
  const Vec3Lanes flub_t = ((-m.six_pi_eta) * shear) * dvt;

  // contact: linear springs, Coulomb cap, history in the tangent plane
  out.contact = zero > h;
  out.too_deep = Mask4{_mm256_setzero_pd()};
  Lanes4 fc_n = zero;
  Vec3Lanes u{zero, zero, zero}, fc_t{zero, zero, zero};
  if (any(out.contact)) {
    const Lanes4 delta = -h;
    out.too_deep = out.contact && delta > Lanes4::all(m.overlap_max);
    fc_n = where(out.contact, m.kn * delta);
    u = p.history;
    if (m.update_history) {
      // rotate_history_into_plane(), then the increment
      const Lanes4 before = dot(u, u);
      const Lanes4 un = dot(u, n);
      u = u - un * n;
      const Lanes4 x = un * un / select(before > zero, before, one);
      Lanes4 scale = one + x * (0.5 + 0.375 * x);
      const Mask4 exact = x >= Lanes4::all(1e-5);
      if (any(exact)) scale = select(exact, select(one > x, sqrt(one / (one - x)), one), scale);
      u = scale * u + m.dt * dvt;
    }
    // tangential_contact_force()
    fc_t = (-m.kt) * u;
    const Lanes4 ft_sq = dot(fc_t, fc_t);
    const Lanes4 cap = m.mu * fc_n;
    const Mask4 sliding = ft_sq > cap * cap;
    if (any(sliding)) {
      const Lanes4 scale = select(sliding, cap / sqrt(ft_sq), one);
      fc_t = scale * fc_t;
      u = scale * u;
    }
    u = where(out.contact, u);
    fc_t = where(out.contact, fc_t);
  }
  out.history = u;

  // repulsion_force(), regularised like the lubrication
  Lanes4 frep = zero;
  if (m.krep > 0.0) frep = Lanes4::all(m.krep) / (h_eff * sqrt(sqrt(h_eff)));

  const Vec3Lanes ftan = flub_t + fc_t;
  out.force = (flub_n + fc_n + frep) * n + ftan;
  // torques: lever arm of the tangential forces, plus the pump couple
  const Vec3Lanes nxft = cross(n, ftan);
  Vec3Lanes pump_torque{zero, zero, zero};
  if (m.level == Lubrication::Full)
    pump_torque = where(pump > zero, ((-m.pi_eta) * pump) * (p.dw - dot(p.dw, n) * n));
  out.torque_i = pump_torque - m.ai * nxft;
  out.torque_j = -1.0 * (pump_torque + m.aj * nxft);
  return out;
}

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#endif
