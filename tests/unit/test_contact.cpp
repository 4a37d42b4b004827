// Unit tests of the kinematics, frictional contact and repulsion kernels in
// lubcontact_kernels.h.

#include "lubcontact_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace LubContact;

namespace {

typedef long double ld;

double norm(const double v[3])
{
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

void random_unit(std::mt19937 &gen, double n[3])
{
  std::normal_distribution<double> g(0.0, 1.0);
  double s;
  do {
    for (int k = 0; k < 3; k++) n[k] = g(gen);
    s = norm(n);
  } while (s < 1e-3);
  for (int k = 0; k < 3; k++) n[k] /= s;
}

void random_vec(std::mt19937 &gen, double scale, double v[3])
{
  std::uniform_real_distribution<double> u(-scale, scale);
  for (int k = 0; k < 3; k++) v[k] = u(gen);
}

// long-double cross product, written out independently of the header
void lcross(const ld a[3], const ld b[3], ld c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

}    // namespace

/* ------------------------------------------------------------------------ */
/* surface tangential velocity                                               */

// Physical definition: velocity of the material point of sphere i at its
// surface point facing j (x_i - a_i n), minus that of sphere j at its surface
// point facing i (x_j + a_j n), projected on the tangent plane.
TEST(SurfaceVelocity, MatchesContactPointKinematics)
{
  std::mt19937 gen(12345);
  for (int trial = 0; trial < 200; trial++) {
    double n[3], vr[3], wi[3], wj[3], dvt[3];
    random_unit(gen, n);
    random_vec(gen, 2.0, vr);
    random_vec(gen, 3.0, wi);
    random_vec(gen, 3.0, wj);
    const double ai = 0.5 + 0.3 * (trial % 3), aj = 0.7 - 0.1 * (trial % 2);
    surface_tangential_velocity(vr, n, wi, wj, ai, aj, dvt);

    ld ln[3], lwi[3], lwj[3], ri[3], rj[3], ui[3], uj[3], rel[3];
    for (int k = 0; k < 3; k++) {
      ln[k] = n[k];
      lwi[k] = wi[k];
      lwj[k] = wj[k];
      ri[k] = -(ld) ai * ln[k];    // lever arm of i's gap-facing point
      rj[k] = (ld) aj * ln[k];     // lever arm of j's gap-facing point
    }
    lcross(lwi, ri, ui);
    lcross(lwj, rj, uj);
    for (int k = 0; k < 3; k++) rel[k] = (ld) vr[k] + ui[k] - uj[k];
    const ld rn = rel[0] * ln[0] + rel[1] * ln[1] + rel[2] * ln[2];
    for (int k = 0; k < 3; k++) {
      const ld want = rel[k] - rn * ln[k];
      EXPECT_NEAR(dvt[k], (double) want, 1e-14 * 10.0) << "trial " << trial << " k " << k;
    }
  }
}

// Pair rotating rigidly at rate W: v_i - v_j = W x r_ij, w_i = w_j = W.  The
// surfaces at the gap move apart tangentially only by h W x n.
TEST(SurfaceVelocity, RigidRotationGivesOrderH)
{
  std::mt19937 gen(777);
  for (double h : {0.0, 1e-6, 1e-3, 0.05}) {
    for (int trial = 0; trial < 50; trial++) {
      double n[3], W[3], vr[3], dvt[3], r[3];
      random_unit(gen, n);
      random_vec(gen, 5.0, W);
      const double ai = 0.5, aj = 0.7;
      const double dist = ai + aj + h;
      for (int k = 0; k < 3; k++) r[k] = dist * n[k];
      cross3(W, r, vr);
      surface_tangential_velocity(vr, n, W, W, ai, aj, dvt);
      double wxn[3];
      cross3(W, n, wxn);
      const double scale = dist * norm(W);
      for (int k = 0; k < 3; k++)
        EXPECT_NEAR(dvt[k], h * wxn[k], 8e-16 * scale) << "h=" << h << " k=" << k;
    }
  }
}

TEST(SurfaceVelocity, RollingWithoutSlipGivesZero)
{
  std::mt19937 gen(4242);
  for (int trial = 0; trial < 100; trial++) {
    double n[3], w[3], vr[3], dvt[3], zero[3] = {0, 0, 0};
    random_unit(gen, n);
    random_vec(gen, 4.0, w);
    const double a = 0.6;
    // (1) equal spheres counter-rotating like gears about fixed centres
    double mw[3] = {-w[0], -w[1], -w[2]};
    surface_tangential_velocity(zero, n, w, mw, a, a, dvt);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(dvt[k], 0.0, 1e-15 * a * norm(w));
    // (2) sphere i rolling over a fixed equal sphere j: v_i = a w_i x n
    cross3(w, n, vr);
    for (int k = 0; k < 3; k++) vr[k] *= a;
    surface_tangential_velocity(vr, n, w, zero, a, a, dvt);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(dvt[k], 0.0, 2e-15 * a * norm(w));
    // (3) unequal gears: a_i w_i = -a_j w_j
    const double ai = 0.5, aj = 0.7;
    double wj[3];
    for (int k = 0; k < 3; k++) wj[k] = -ai / aj * w[k];
    surface_tangential_velocity(zero, n, w, wj, ai, aj, dvt);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(dvt[k], 0.0, 2e-15 * ai * norm(w));
  }
}

TEST(SurfaceVelocity, NormalApproachAndTwistGiveZero)
{
  std::mt19937 gen(99);
  for (int trial = 0; trial < 100; trial++) {
    double n[3], vr[3], wi[3], wj[3], dvt[3];
    random_unit(gen, n);
    const double V = -1.7 + 0.03 * trial, si = 0.9 * trial - 20, sj = -2.0;
    for (int k = 0; k < 3; k++) {
      vr[k] = V * n[k];
      wi[k] = si * n[k];    // spinning about the line of centres: no sliding
      wj[k] = sj * n[k];
    }
    surface_tangential_velocity(vr, n, wi, wj, 0.5, 0.7, dvt);
    const double scale = std::fabs(V) + 0.5 * std::fabs(si) + 0.7 * std::fabs(sj);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(dvt[k], 0.0, 4e-16 * scale);
  }
}

TEST(SurfaceVelocity, TangentialTranslationPassesThrough)
{
  const double n[3] = {0.0, 0.0, 1.0}, vr[3] = {0.3, -0.2, 5.0}, zero[3] = {0, 0, 0};
  double dvt[3];
  surface_tangential_velocity(vr, n, zero, zero, 0.5, 0.7, dvt);
  EXPECT_EQ(dvt[0], 0.3);
  EXPECT_EQ(dvt[1], -0.2);
  EXPECT_EQ(dvt[2], 0.0);
  // sphere i spinning about +y alone, n = +z: its bottom point moves -a_i w x
  const double wy[3] = {0.0, 2.0, 0.0};
  surface_tangential_velocity(zero, n, wy, zero, 0.5, 0.7, dvt);
  EXPECT_DOUBLE_EQ(dvt[0], -1.0);
  EXPECT_EQ(dvt[1], 0.0);
  EXPECT_EQ(dvt[2], 0.0);
}

TEST(SurfaceVelocity, AlwaysPerpendicularToN)
{
  std::mt19937 gen(2024);
  for (int trial = 0; trial < 1000; trial++) {
    double n[3], vr[3], wi[3], wj[3], dvt[3];
    random_unit(gen, n);
    random_vec(gen, 3.0, vr);
    random_vec(gen, 10.0, wi);
    random_vec(gen, 10.0, wj);
    surface_tangential_velocity(vr, n, wi, wj, 0.5, 0.7, dvt);
    const double scale = norm(vr) + 0.5 * norm(wi) + 0.7 * norm(wj);
    EXPECT_LT(std::fabs(dot3(dvt, n)), 1e-15 * scale * 4) << "trial " << trial;
  }
}

/* ------------------------------------------------------------------------ */
/* history rotation                                                          */

TEST(History, RotationPreservesLengthAndProjects)
{
  std::mt19937 gen(31337);
  for (int trial = 0; trial < 1000; trial++) {
    double n[3], u[3], u0[3];
    random_unit(gen, n);
    random_vec(gen, 1e-3, u);
    for (int k = 0; k < 3; k++) u0[k] = u[k];
    const double un0 = dot3(u0, n);
    const double len0 = norm(u0);
    // skip the degenerate u nearly parallel to n (direction then undefined)
    if (std::fabs(un0) > 0.99 * len0) continue;
    rotate_history_into_plane(u, n);
    double p[3], c[3];    // the projection u0 - (u0.n) n
    for (int k = 0; k < 3; k++) p[k] = u0[k] - un0 * n[k];
    // round-off of the projection is magnified by the rescale |u0|/|p|
    const double magnify = len0 / norm(p);
    EXPECT_NEAR(norm(u) / len0, 1.0, 1e-14) << "trial " << trial;
    EXPECT_LT(std::fabs(dot3(u, n)), 2e-15 * len0 * magnify) << "trial " << trial;
    // the direction is that of the projection
    cross3(u, p, c);
    EXPECT_LT(norm(c), 1e-13 * len0 * norm(p));
    EXPECT_GT(dot3(u, p), 0.0);
  }
}

TEST(History, InPlaneHistoryUnchanged)
{
  const double n[3] = {0.0, 0.6, 0.8};
  double u[3] = {1e-4, 0.8e-4, -0.6e-4};    // u.n = 0 exactly in real numbers
  const double u0[3] = {u[0], u[1], u[2]};
  rotate_history_into_plane(u, n);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(u[k], u0[k], 1e-19);
}

TEST(History, ZeroHistoryStaysZero)
{
  const double n[3] = {0.48, -0.6, 0.64};
  double u[3] = {0.0, 0.0, 0.0};
  rotate_history_into_plane(u, n);
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
  EXPECT_EQ(u[2], 0.0);
}

// A contact that rolls round: n turns by a small angle each step.  The
// history follows the tangent plane without drifting in length.
TEST(History, FollowsRotatingNormalWithoutDrift)
{
  double u[3] = {0.0, 2e-4, 0.0};
  const double len0 = norm(u);
  const double dtheta = 1e-3;
  for (int s = 1; s <= 3000; s++) {
    const double th = s * dtheta;
    const double n[3] = {std::sin(th), 0.0, std::cos(th)};
    rotate_history_into_plane(u, n);
    EXPECT_LT(std::fabs(dot3(u, n)), 1e-15 * len0);
  }
  EXPECT_NEAR(norm(u) / len0, 1.0, 1e-12);
}

// The length-restoring factor comes from its series for small turns and
// from the square root otherwise; both sides of the switch keep |u| exactly.
TEST(History, SeriesAndExactRescaleAgreeAtTheSwitch)
{
  for (double x : {1e-8, 0.9e-5, 1.1e-5, 1e-3}) {
    const double th = std::asin(std::sqrt(x));    // (u.n)^2 / |u|^2 = x
    const double n[3] = {std::sin(th), 0.0, std::cos(th)};
    double u[3] = {3e-4, 0.0, 0.0};
    rotate_history_into_plane(u, n);
    EXPECT_NEAR(norm(u) / 3e-4, 1.0, 2e-15) << "x=" << x;
    EXPECT_LT(std::fabs(dot3(u, n)), 1e-15 * 3e-4) << "x=" << x;
  }
}

/* ------------------------------------------------------------------------ */
/* tangential contact with Coulomb cap                                       */

namespace {
const double kKn = 20000.0;
const double kKt = 2.0 / 7.0 * kKn;
}    // namespace

TEST(TangentialContact, ElasticBelowCap)
{
  const double mu = 0.2, fn = 50.0;     // cap 10
  double u[3] = {1e-4, -2e-4, 3e-4};    // |kt u| = 5714.3 * 3.74e-4 = 2.14 < 10
  const double u0[3] = {u[0], u[1], u[2]};
  double ft[3];
  const bool sliding = tangential_contact_force(kKt, mu, fn, u, ft);
  EXPECT_FALSE(sliding);
  for (int k = 0; k < 3; k++) {
    EXPECT_DOUBLE_EQ(ft[k], -kKt * u0[k]);
    EXPECT_EQ(u[k], u0[k]);    // history untouched while sticking
  }
  EXPECT_LT(norm(ft), mu * fn);
}

TEST(TangentialContact, CappedAboveCap)
{
  std::mt19937 gen(5);
  for (int trial = 0; trial < 200; trial++) {
    const double mu = 0.05 + 0.01 * (trial % 50), fn = 1.0 + trial;
    double dir[3];
    random_unit(gen, dir);
    const double over = 1.001 + 0.05 * trial;    // how far beyond the cap
    const double len = over * mu * fn / kKt;
    double u[3], u0[3], ft[3];
    for (int k = 0; k < 3; k++) u0[k] = u[k] = len * dir[k];
    const bool sliding = tangential_contact_force(kKt, mu, fn, u, ft);
    EXPECT_TRUE(sliding);
    EXPECT_NEAR(norm(ft) / (mu * fn), 1.0, 1e-14);
    // direction opposes the displacement
    double c[3];
    cross3(ft, u0, c);
    EXPECT_LT(norm(c), 1e-14 * norm(ft) * norm(u0));
    EXPECT_LT(dot3(ft, u0), 0.0);
    // history rescaled so that the spring gives exactly the capped force
    for (int k = 0; k < 3; k++) EXPECT_NEAR(-kKt * u[k], ft[k], 1e-14 * mu * fn);
    EXPECT_NEAR(norm(u) * kKt / (mu * fn), 1.0, 1e-14);
  }
}

TEST(TangentialContact, ZeroFrictionGivesZeroForce)
{
  double u[3] = {1e-4, 2e-4, -1e-4}, ft[3];
  tangential_contact_force(kKt, 0.0, 100.0, u, ft);
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(ft[k], 0.0);
    EXPECT_TRUE(std::isfinite(u[k]));
    EXPECT_EQ(u[k], 0.0);    // a frictionless contact stores no tangential spring
  }
  double z[3] = {0.0, 0.0, 0.0};
  EXPECT_FALSE(tangential_contact_force(kKt, 0.0, 100.0, z, ft));
  for (int k = 0; k < 3; k++) EXPECT_EQ(ft[k], 0.0);
}

// Steady sliding: u += v dt each step.  |F_t| grows linearly, k_t v t, until
// it reaches mu F_n, then stays there with |u| = mu F_n / k_t.  On reversal
// the spring unloads at once (the rescaled history is what makes it so).
TEST(TangentialContact, SteadySlidingAccumulation)
{
  const double mu = 0.2, fn = 30.0;        // cap 6
  const double vt[3] = {0.6, 0.8, 0.0};    // unit direction
  const double vdt = 3.3e-5;               // |v| dt
  const double cap = mu * fn;
  const double nstar = cap / (kKt * vdt);    // 31.8 steps to reach the cap
  double u[3] = {0.0, 0.0, 0.0}, ft[3];
  int first_slide = -1;
  for (int s = 1; s <= 200; s++) {
    for (int k = 0; k < 3; k++) u[k] += vt[k] * vdt;
    const bool sliding = tangential_contact_force(kKt, mu, fn, u, ft);
    const double expect = std::min(kKt * vdt * s, cap);
    EXPECT_NEAR(norm(ft), expect, 1e-12 * cap) << "step " << s;
    EXPECT_EQ(sliding, s > nstar) << "step " << s;
    EXPECT_LT(dot3(ft, vt), 0.0);
    if (sliding && first_slide < 0) first_slide = s;
  }
  EXPECT_EQ(first_slide, (int) std::ceil(nstar));
  EXPECT_NEAR(norm(u), cap / kKt, 1e-14 * cap / kKt);
  // reverse the sliding direction: elastic unloading starts immediately
  for (int s = 1; s <= 10; s++) {
    for (int k = 0; k < 3; k++) u[k] -= vt[k] * vdt;
    const bool sliding = tangential_contact_force(kKt, mu, fn, u, ft);
    EXPECT_FALSE(sliding);
    EXPECT_NEAR(norm(ft), cap - kKt * vdt * s, 1e-12 * cap) << "reverse step " << s;
  }
}

/* ------------------------------------------------------------------------ */
/* energy and repulsion                                                      */

TEST(ContactEnergy, Value)
{
  const double delta = 1.5e-3;
  const double u[3] = {1e-4, -2e-4, 3e-5};
  // 0.5*20000*2.25e-6 + 0.5*(40000/7)*(1e-8 + 4e-8 + 9e-10)
  const ld want = 0.0225L + 0.5L * (40000.0L / 7.0L) * 5.09e-8L;
  EXPECT_NEAR(contact_energy(kKn, kKt, delta, u), (double) want, 1e-15);
  // consistent with the forces: dE/ddelta = kn delta, dE/du = kt u
  const double eps = 1e-9;
  const double dEdd =
      (contact_energy(kKn, kKt, delta + eps, u) - contact_energy(kKn, kKt, delta - eps, u)) /
      (2 * eps);
  EXPECT_NEAR(dEdd / (kKn * delta), 1.0, 1e-5);
  double up[3] = {u[0], u[1] + eps, u[2]}, um[3] = {u[0], u[1] - eps, u[2]};
  const double dEdu =
      (contact_energy(kKn, kKt, delta, up) - contact_energy(kKn, kKt, delta, um)) / (2 * eps);
  EXPECT_NEAR(dEdu / (kKt * u[1]), 1.0, 1e-5);
  const double zero[3] = {0.0, 0.0, 0.0};
  EXPECT_EQ(contact_energy(kKn, kKt, 0.0, zero), 0.0);
}

TEST(Repulsion, EqualsPowerLaw)
{
  for (double k : {1e-3, 1.0, 37.5}) {
    for (double h = 1e-7; h < 0.2; h *= 1.7) {
      const double want = k * std::pow(h, -1.25);
      EXPECT_NEAR(repulsion_force(k, h) / want, 1.0, 1e-14) << "k=" << k << " h=" << h;
    }
  }
  // halving the gap multiplies the force by 2^(5/4)
  EXPECT_NEAR(repulsion_force(1.0, 5e-4) / repulsion_force(1.0, 1e-3), std::pow(2.0, 1.25), 1e-14);
  EXPECT_DOUBLE_EQ(repulsion_force(2.0, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(repulsion_force(1.0, 16.0), 1.0 / 32.0);
}
