/* -*- c++ -*- ----------------------------------------------------------
   LubContact: the 3-vector interface of lubcontact_kernels.h (load,
   store3, +, -, scalar *, dot, cross, all_finite) on AVX2 registers, for the
   pair loop built with -mavx2 -mfma (pair_lubcontact_avx2.cpp).

   One 3-vector fills the low three lanes of a __m256d; the fourth lane is
   kept zero, so that sums over lanes are sums over x, y, z.  Only that
   file includes this header, and only on a CPU with AVX2 and FMA does the
   pair style run what it compiles.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_VEC3_AVX2_H
#define LUBCONTACT_VEC3_AVX2_H

#include <immintrin.h>

namespace LubContact {

// exactly three doubles are read and written: the row after may be another array's
struct Vec3Avx2 {
  __m256d v;
  static Vec3Avx2 load(const double *p)
  {
    return {_mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p)), _mm_load_sd(p + 2), 1)};
  }
};

inline namespace LUBCONTACT_ISA {

inline void store3(double *p, const Vec3Avx2 &a)
{
  _mm_storeu_pd(p, _mm256_castpd256_pd128(a.v));
  _mm_store_sd(p + 2, _mm256_extractf128_pd(a.v, 1));
}
inline Vec3Avx2 operator+(const Vec3Avx2 &a, const Vec3Avx2 &b)
{
  return {_mm256_add_pd(a.v, b.v)};
}
inline Vec3Avx2 operator-(const Vec3Avx2 &a, const Vec3Avx2 &b)
{
  return {_mm256_sub_pd(a.v, b.v)};
}
inline Vec3Avx2 operator*(double s, const Vec3Avx2 &a)
{
  return {_mm256_mul_pd(_mm256_set1_pd(s), a.v)};
}
inline double dot(const Vec3Avx2 &a, const Vec3Avx2 &b)
{
  // the fourth lane of the product is zero
  const __m256d p = _mm256_mul_pd(a.v, b.v);
  const __m128d pairs = _mm_add_pd(_mm256_castpd256_pd128(p), _mm256_extractf128_pd(p, 1));
  return _mm_cvtsd_f64(_mm_add_sd(pairs, _mm_unpackhi_pd(pairs, pairs)));
}
// no lane is infinite or NaN: a - a is 0 for finite a and NaN otherwise
inline bool all_finite(const Vec3Avx2 &a)
{
  const __m256d d = _mm256_sub_pd(a.v, a.v);
  return _mm256_movemask_pd(_mm256_cmp_pd(d, d, _CMP_UNORD_Q)) == 0;
}
inline Vec3Avx2 cross(const Vec3Avx2 &a, const Vec3Avx2 &b)
{
  // (y, z, x, 0) of each; a * b_yzx - a_yzx * b is the cross product in (z, x, y) order
  const __m256d a_yzx = _mm256_permute4x64_pd(a.v, _MM_SHUFFLE(3, 0, 2, 1));
  const __m256d b_yzx = _mm256_permute4x64_pd(b.v, _MM_SHUFFLE(3, 0, 2, 1));
  const __m256d c_zxy = _mm256_fmsub_pd(a.v, b_yzx, _mm256_mul_pd(a_yzx, b.v));
  return {_mm256_permute4x64_pd(c_zxy, _MM_SHUFFLE(3, 0, 2, 1))};
}

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#endif
