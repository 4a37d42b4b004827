/* -*- c++ -*- ----------------------------------------------------------
   LubContact: eight doubles in the lanes of one AVX-512 register, one pair
   per lane, for the lane form of the pair loop built for AVX-512
   (pair_lubcontact_avx512.cpp): the operations lubcontact_lanes.h needs,
   the logarithm of lubcontact_kernels.h lane-wise, and the transposes
   between eight rows of four doubles and lanes (eight shuffles).  Only code
   compiled for AVX-512 includes this header.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_LANES_AVX512_H
#define LUBCONTACT_LANES_AVX512_H

#include "lubcontact_kernels.h"

#include <immintrin.h>
#include <initializer_list>

namespace LubContact {

struct Mask8 {
  __mmask8 v;
};
struct Lanes8 {
  using Mask = Mask8;
  static constexpr int WIDTH = 8;
  __m512d v;
  static Lanes8 load(const double *p) { return {_mm512_load_pd(p)}; }    // 64-byte aligned
  static Lanes8 all(double s) { return {_mm512_set1_pd(s)}; }
  void store(double *p) const { _mm512_storeu_pd(p, v); }
};
inline namespace LUBCONTACT_ISA {
inline Lanes8 operator+(Lanes8 a, Lanes8 b) { return {_mm512_add_pd(a.v, b.v)}; }
inline Lanes8 operator-(Lanes8 a, Lanes8 b) { return {_mm512_sub_pd(a.v, b.v)}; }
inline Lanes8 operator*(Lanes8 a, Lanes8 b) { return {_mm512_mul_pd(a.v, b.v)}; }
inline Lanes8 operator/(Lanes8 a, Lanes8 b) { return {_mm512_div_pd(a.v, b.v)}; }
inline Lanes8 operator*(double s, Lanes8 a) { return {_mm512_mul_pd(_mm512_set1_pd(s), a.v)}; }
inline Lanes8 operator+(double s, Lanes8 a) { return {_mm512_add_pd(_mm512_set1_pd(s), a.v)}; }
inline Lanes8 operator-(Lanes8 a) { return {_mm512_sub_pd(_mm512_setzero_pd(), a.v)}; }
inline Lanes8 sqrt(Lanes8 a) { return {_mm512_sqrt_pd(a.v)}; }
inline Lanes8 fma(Lanes8 a, Lanes8 b, Lanes8 c) { return {_mm512_fmadd_pd(a.v, b.v, c.v)}; }
inline Lanes8 fms(Lanes8 a, Lanes8 b, Lanes8 c) { return {_mm512_fmsub_pd(a.v, b.v, c.v)}; }
inline Mask8 operator<(Lanes8 a, Lanes8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline Mask8 operator>(Lanes8 a, Lanes8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline Mask8 operator>=(Lanes8 a, Lanes8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ)}; }
inline Mask8 operator&&(Mask8 a, Mask8 b) { return {static_cast<__mmask8>(a.v & b.v)}; }
inline Mask8 operator||(Mask8 a, Mask8 b) { return {static_cast<__mmask8>(a.v | b.v)}; }
inline bool any(Mask8 m) { return m.v != 0; }
inline int lanes_of(Mask8 m) { return m.v; }
inline Mask8 non_finite(Lanes8 a)
{
  const __m512d d = _mm512_sub_pd(a.v, a.v);
  return {_mm512_cmp_pd_mask(d, d, _CMP_UNORD_Q)};
}
inline Lanes8 select(Mask8 m, Lanes8 a, Lanes8 b) { return {_mm512_mask_blend_pd(m.v, b.v, a.v)}; }
inline Lanes8 where(Mask8 m, Lanes8 a) { return {_mm512_maskz_mov_pd(m.v, a.v)}; }
inline Lanes8 log_positive(Lanes8 x)
{
  const __m512i bits = _mm512_castpd_si512(x.v);
  const __m512i e = _mm512_srai_epi64(_mm512_sub_epi64(bits, _mm512_set1_epi64(0x3fe6a09e667f3bcdLL)), 52);
  const __m512i mbits = _mm512_sub_epi64(bits, _mm512_slli_epi64(e, 52));
  const Lanes8 m{_mm512_castsi512_pd(mbits)};
  const Lanes8 ef{_mm512_cvtepi64_pd(e)};
  const Lanes8 one = Lanes8::all(1.0);
  const Lanes8 s = (m - one) / (m + one);
  const Lanes8 z = s * s;
  Lanes8 series = Lanes8::all(2.0 / 21);
  for (const double c : {2.0 / 19, 2.0 / 17, 2.0 / 15, 2.0 / 13, 2.0 / 11, 2.0 / 9, 2.0 / 7, 2.0 / 5, 2.0 / 3, 2.0})
    series = Lanes8{_mm512_fmadd_pd(z.v, series.v, _mm512_set1_pd(c))};
  return Lanes8{_mm512_fmadd_pd(ef.v, _mm512_set1_pd(0.69314718055994530942), (s * series).v)};
}

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#include "lubcontact_lanes.h"

namespace LubContact {
inline namespace LUBCONTACT_ISA {

// the halves of two registers: low = (a0..a3, b0..b3), high = (a4..a7, b4..b7)
inline __m512d low_halves(__m512d a, __m512d b)
{
  return _mm512_permutex2var_pd(a, _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), b);
}
inline __m512d high_halves(__m512d a, __m512d b)
{
  return _mm512_permutex2var_pd(a, _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15), b);
}

// eight consecutive 32-byte rows (x, y, z, w) -> the lanes of x, y, z (and w)
inline Vec3L<Lanes8> rows_to_lanes(const double *p, Lanes8 *w)
{
  const __m512d r01 = _mm512_loadu_pd(p), r23 = _mm512_loadu_pd(p + 8),
                r45 = _mm512_loadu_pd(p + 16), r67 = _mm512_loadu_pd(p + 24);
  // (x0 x1 x2 x3 y0 y1 y2 y3) and (z0 .. z3 w0 .. w3) of rows 0-3, then 4-7
  const __m512i xy = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13);
  const __m512i zw = _mm512_setr_epi64(2, 6, 10, 14, 3, 7, 11, 15);
  const __m512d xy03 = _mm512_permutex2var_pd(r01, xy, r23), zw03 = _mm512_permutex2var_pd(r01, zw, r23);
  const __m512d xy47 = _mm512_permutex2var_pd(r45, xy, r67), zw47 = _mm512_permutex2var_pd(r45, zw, r67);
  if (w) w->v = high_halves(zw03, zw47);
  return {Lanes8{low_halves(xy03, xy47)}, Lanes8{high_halves(xy03, xy47)},
          Lanes8{low_halves(zw03, zw47)}};
}

inline void lanes_to_rows(const Vec3L<Lanes8> &a, double *p, Lanes8 w = Lanes8::all(0.0))
{
  const __m512d xy03 = low_halves(a.x.v, a.y.v), zw03 = low_halves(a.z.v, w.v);
  const __m512d xy47 = high_halves(a.x.v, a.y.v), zw47 = high_halves(a.z.v, w.v);
  const __m512i even = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13);    // rows 0, 1 of four
  const __m512i odd = _mm512_setr_epi64(2, 6, 10, 14, 3, 7, 11, 15);    // rows 2, 3
  _mm512_storeu_pd(p, _mm512_permutex2var_pd(xy03, even, zw03));
  _mm512_storeu_pd(p + 8, _mm512_permutex2var_pd(xy03, odd, zw03));
  _mm512_storeu_pd(p + 16, _mm512_permutex2var_pd(xy47, even, zw47));
  _mm512_storeu_pd(p + 24, _mm512_permutex2var_pd(xy47, odd, zw47));
}

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#endif
