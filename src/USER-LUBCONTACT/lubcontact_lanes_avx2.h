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
  using Mask = Mask4;
  static constexpr int WIDTH = 4;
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
inline Lanes4 fma(Lanes4 a, Lanes4 b, Lanes4 c) { return {_mm256_fmadd_pd(a.v, b.v, c.v)}; }
inline Lanes4 fms(Lanes4 a, Lanes4 b, Lanes4 c) { return {_mm256_fmsub_pd(a.v, b.v, c.v)}; }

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

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#include "lubcontact_lanes.h"

namespace LubContact {
inline namespace LUBCONTACT_ISA {

using Vec3Lanes = Vec3L<Lanes4>;
using LanePairs = LanePairsOf<Lanes4>;
using LanePairResults = LanePairResultsOf<Lanes4>;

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

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#endif
