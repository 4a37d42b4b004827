// The AVX2 3-vectors of lubcontact_vec3_avx2.h and the kernels' generic
// forms compiled for them agree with the plain Vec3 forms.  This file is
// built with -mavx2 -mfma into its own executable, and only where the
// build machine can run it (tests/CMakeLists.txt).

#define LUBCONTACT_ISA avx2
#include "lubcontact_kernels.h"
#include "lubcontact_vec3_avx2.h"

#include "unit_random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace LubContact;

namespace {

Vec3Avx2 to_avx2(const Vec3 &a)
{
  const double p[3] = {a.x, a.y, a.z};
  return Vec3Avx2::load(p);
}

Vec3 from_avx2(const Vec3Avx2 &a)
{
  double p[3];
  store3(p, a);
  return Vec3::load(p);
}

void expect_close(const Vec3 &got, const Vec3 &want, double tol, int trial)
{
  const double scale = std::max(1.0, std::sqrt(dot(want, want)));
  EXPECT_NEAR(got.x, want.x, tol * scale) << "trial " << trial;
  EXPECT_NEAR(got.y, want.y, tol * scale) << "trial " << trial;
  EXPECT_NEAR(got.z, want.z, tol * scale) << "trial " << trial;
}

}    // namespace

TEST(Vec3Avx2, LoadAndStoreTouchExactlyThreeDoubles)
{
  double row[5] = {-7.0, 1.0, 2.0, 3.0, -9.0};
  const Vec3Avx2 a = Vec3Avx2::load(row + 1);
  double out[5] = {-5.0, 0.0, 0.0, 0.0, -6.0};
  store3(out + 1, a);
  EXPECT_EQ(out[0], -5.0);
  EXPECT_EQ(out[1], 1.0);
  EXPECT_EQ(out[2], 2.0);
  EXPECT_EQ(out[3], 3.0);
  EXPECT_EQ(out[4], -6.0);
  // the fourth lane is zero, so dot products see only x, y, z
  EXPECT_EQ(dot(a, a), 14.0);
}

TEST(Vec3Avx2, OperationsMatchVec3)
{
  std::mt19937 gen(2024);
  for (int trial = 0; trial < 500; trial++) {
    const Vec3 a = random_vec3(gen, 3.0), b = random_vec3(gen, 2.0);
    const double s = std::uniform_real_distribution<double>(-4.0, 4.0)(gen);
    const Vec3Avx2 va = to_avx2(a), vb = to_avx2(b);
    expect_close(from_avx2(va + vb), a + b, 0.0, trial);
    expect_close(from_avx2(va - vb), a - b, 0.0, trial);
    expect_close(from_avx2(s * va), s * a, 0.0, trial);
    expect_close(from_avx2(cross(va, vb)), cross(a, b), 1e-15, trial);
    EXPECT_NEAR(dot(va, vb), dot(a, b), 1e-15 * 10.0) << "trial " << trial;
  }
}

TEST(Vec3Avx2, AllFiniteFindsInfAndNaNInAnyLane)
{
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double finite[3] = {1.0, -2.0, 1e300};
  EXPECT_TRUE(all_finite(Vec3Avx2::load(finite)));
  for (int lane = 0; lane < 3; lane++)
    for (double bad : {inf, -inf, nan}) {
      double p[3] = {1.0, 2.0, 3.0};
      p[lane] = bad;
      EXPECT_FALSE(all_finite(Vec3Avx2::load(p))) << "lane " << lane;
      EXPECT_FALSE(all_finite(Vec3::load(p))) << "lane " << lane;
    }
}

// the contact and kinematics kernels, written once, give the same numbers for
// both vector types (to the rounding that FMA changes)
TEST(Vec3Avx2, KernelsMatchVec3)
{
  std::mt19937 gen(99);
  int sliding = 0;
  for (int trial = 0; trial < 500; trial++) {
    Vec3 n = random_vec3(gen, 1.0);
    n = (1.0 / std::sqrt(dot(n, n))) * n;
    const Vec3 vr = random_vec3(gen, 2.0), wi = random_vec3(gen, 3.0), wj = random_vec3(gen, 3.0);
    const double ai = 0.5, aj = 0.7;
    const Vec3 dvt = surface_tangential_velocity(vr, n, wi, wj, ai, aj);
    expect_close(from_avx2(surface_tangential_velocity(to_avx2(vr), to_avx2(n), to_avx2(wi),
                                                       to_avx2(wj), ai, aj)),
                 dvt, 1e-14, trial);

    Vec3 u = random_vec3(gen, 0.001);
    Vec3Avx2 vu = to_avx2(u);
    rotate_history_into_plane(u, n);
    rotate_history_into_plane(vu, to_avx2(n));
    expect_close(from_avx2(vu), u, 1e-14, trial);

    Vec3 ft;
    Vec3Avx2 vft;
    const double fn = std::uniform_real_distribution<double>(0.0, 60.0)(gen);
    const bool slides = tangential_contact_force(5000.0, 0.2, fn, u, ft);
    EXPECT_EQ(tangential_contact_force(5000.0, 0.2, fn, vu, vft), slides) << "trial " << trial;
    sliding += slides;
    expect_close(from_avx2(vft), ft, 1e-13, trial);
    expect_close(from_avx2(vu), u, 1e-13, trial);
    EXPECT_NEAR(contact_energy(2e4, 5000.0, 1e-3, vu), contact_energy(2e4, 5000.0, 1e-3, u),
                1e-12);
  }
  EXPECT_GT(sliding, 50);     // both the sticking and the sliding branch were taken
  EXPECT_LT(sliding, 450);
}
