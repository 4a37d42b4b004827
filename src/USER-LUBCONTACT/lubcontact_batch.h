/* -*- c++ -*- ----------------------------------------------------------
   LubContact: a batch of doubles, one sphere pair per lane, for the SIMD
   form of the pair loop; pair_forces<Batch> of lubcontact_kernels.h works
   on BATCH_WIDTH pairs at once.

   The width is the compiler's: 8 with AVX-512, 4 with AVX, 2 with SSE2 or
   NEON, taken from the instruction set the package is compiled for (CMake
   option LUBCONTACT_ARCH, or a LAMMPS build's own flags).  A Batch is a
   GCC/Clang vector type, so +, -, *, / (also with a double on either
   side), comparisons (to a BatchMask of all-ones or all-zero lanes) and
   ?: on masks are the compiler's own; this header adds the few words
   lubcontact_kernels.h speaks: select, any, sqrt, and the bit views its
   logarithm needs.  Without vector types, or with LUBCONTACT_NO_SIMD
   defined, BATCH_WIDTH is 0: there is no SIMD form and the pair style runs
   its one-pair loop.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_BATCH_H
#define LUBCONTACT_BATCH_H

#include <cstdint>
#include <cstring>

#if !defined(LUBCONTACT_NO_SIMD) && defined(__GNUC__) && \
    (defined(__AVX512F__) || defined(__AVX__) || defined(__SSE2__) || defined(__ARM_NEON))
#if defined(__AVX512F__)
#define LUBCONTACT_BATCH_WIDTH 8
#define LUBCONTACT_BATCH_ISA "AVX-512"
#elif defined(__AVX__)
#define LUBCONTACT_BATCH_WIDTH 4
#define LUBCONTACT_BATCH_ISA "AVX"
#elif defined(__SSE2__)
#define LUBCONTACT_BATCH_WIDTH 2
#define LUBCONTACT_BATCH_ISA "SSE2"
#else
#define LUBCONTACT_BATCH_WIDTH 2
#define LUBCONTACT_BATCH_ISA "NEON"
#endif
#else
#define LUBCONTACT_BATCH_WIDTH 0
#define LUBCONTACT_BATCH_ISA "none"
#endif

#if LUBCONTACT_BATCH_WIDTH > 0
#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace LubContact {

constexpr int BATCH_WIDTH = LUBCONTACT_BATCH_WIDTH;
typedef double Batch __attribute__((vector_size(8 * LUBCONTACT_BATCH_WIDTH)));
typedef std::int64_t BatchMask __attribute__((vector_size(8 * LUBCONTACT_BATCH_WIDTH)));
typedef std::uint64_t BatchBits __attribute__((vector_size(8 * LUBCONTACT_BATCH_WIDTH)));

// where m, a; elsewhere b
inline Batch select(BatchMask m, Batch a, Batch b)
{
  return m ? a : b;
}

// bit k set where lane k of m is
inline int lanes_of(BatchMask m)
{
#if defined(__AVX512F__)
  return _mm512_test_epi64_mask(reinterpret_cast<__m512i>(m), reinterpret_cast<__m512i>(m));
#elif defined(__AVX__)
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(m));
#elif defined(__SSE2__)
  return _mm_movemask_pd(reinterpret_cast<__m128d>(m));
#else
  int bits = 0;
  for (int k = 0; k < BATCH_WIDTH; k++) bits |= (m[k] != 0) << k;
  return bits;
#endif
}

inline bool any(BatchMask m)
{
  return lanes_of(m) != 0;
}

inline Batch sqrt(Batch a)
{
#if defined(__AVX512F__)
  // (the masked form: GCC 12's _mm512_sqrt_pd warns about its own undefined source)
  const __m512d v = reinterpret_cast<__m512d>(a);
  return reinterpret_cast<Batch>(_mm512_mask_sqrt_pd(v, 0xff, v));
#elif defined(__AVX__)
  return reinterpret_cast<Batch>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(a)));
#elif defined(__SSE2__)
  return reinterpret_cast<Batch>(_mm_sqrt_pd(reinterpret_cast<__m128d>(a)));
#else
  for (int k = 0; k < BATCH_WIDTH; k++) a[k] = __builtin_sqrt(a[k]);
  return a;
#endif
}

inline BatchBits bits_of(Batch a)
{
  return reinterpret_cast<BatchBits>(a);
}

inline Batch double_of(BatchBits a)
{
  return reinterpret_cast<Batch>(a);
}

// where a is infinite or NaN
inline BatchMask non_finite(Batch a)
{
  const Batch d = a - a;    // 0 for a finite a, else NaN
  return d != d;
}

// BATCH_WIDTH doubles from p (any alignment), and back
inline Batch load_batch(const double *p)
{
  Batch a;
  std::memcpy(&a, p, sizeof a);
  return a;
}

inline void store_batch(double *p, Batch a)
{
  std::memcpy(p, &a, sizeof a);
}

}    // namespace LubContact

#endif
#endif
