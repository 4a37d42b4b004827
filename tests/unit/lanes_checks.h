// The lane form of the pair physics (lubcontact_lanes.h) against the
// one-pair kernels of lubcontact_kernels.h, lane by lane, for a lane type L
// (Lanes4, Lanes8).  Included by test_lanes_avx2.cpp and
// test_lanes_avx512.cpp after their lane header; each calls the checks.

#ifndef LUBCONTACT_LANES_CHECKS_H
#define LUBCONTACT_LANES_CHECKS_H

#include "unit_random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace LubContact;

namespace {

template <class L> L lanes_of_values(const double *v)
{
  alignas(64) double a[L::WIDTH];
  for (int k = 0; k < L::WIDTH; k++) a[k] = v[k];
  return L::load(a);
}

template <class L> void values_of_lanes(const L &a, double *v)
{
  alignas(64) double b[L::WIDTH];
  a.store(b);
  for (int k = 0; k < L::WIDTH; k++) v[k] = b[k];
}

template <class L> Vec3L<L> lanes_of_vec3(const Vec3 *a)
{
  double x[L::WIDTH], y[L::WIDTH], z[L::WIDTH];
  for (int k = 0; k < L::WIDTH; k++) {
    x[k] = a[k].x;
    y[k] = a[k].y;
    z[k] = a[k].z;
  }
  return {lanes_of_values<L>(x), lanes_of_values<L>(y), lanes_of_values<L>(z)};
}

template <class L> Vec3 lane_of(const Vec3L<L> &a, int k)
{
  double x[L::WIDTH], y[L::WIDTH], z[L::WIDTH];
  values_of_lanes(a.x, x);
  values_of_lanes(a.y, y);
  values_of_lanes(a.z, z);
  return {x[k], y[k], z[k]};
}

void expect_close(const Vec3 &got, const Vec3 &want, double tol, const char *what, int trial)
{
  const double scale = std::max(1e-3, std::sqrt(dot(want, want)));
  EXPECT_NEAR(got.x, want.x, tol * scale) << what << ", trial " << trial;
  EXPECT_NEAR(got.y, want.y, tol * scale) << what << ", trial " << trial;
  EXPECT_NEAR(got.z, want.z, tol * scale) << what << ", trial " << trial;
}

// One pair, the way the one-pair loop (pair_lubcontact_loop.h) does it.
struct OnePair {
  Vec3 force, torque_i, torque_j, history;
  bool contact;
};

OnePair one_pair(const Vec3 &del, const Vec3 &vr, const Vec3 &wi, const Vec3 &wj, Vec3 u,
                 const LanePairModel &m)
{
  OnePair out;
  const double r = std::sqrt(dot(del, del));
  const double h = r - (m.ai + m.aj);
  const bool lubricated = h > m.hmin;
  const double h_eff = lubricated ? h : m.hmin;
  const Vec3 n = (1.0 / r) * del;
  const double vn = dot(vr, n);
  const Vec3 dvt = surface_tangential_velocity(vr, n, wi, wj, m.ai, m.aj);
  const Resistance res =
      lubricated ? evaluate_resistance(*m.resistance, h, m.level) : m.at_hmin;
  const double flub_n = -m.six_pi_eta * res.squeeze * vn;
  const Vec3 flub_t = (-m.six_pi_eta * res.shear) * dvt;
  double fc_n = 0.0;
  Vec3 fc_t{0.0, 0.0, 0.0};
  out.contact = h < 0.0;
  if (out.contact) {
    fc_n = m.kn * -h;
    if (m.update_history) {
      rotate_history_into_plane(u, n);
      u = u + m.dt * dvt;
    }
    tangential_contact_force(m.kt, m.mu, fc_n, u, fc_t);
  } else {
    u = Vec3{0.0, 0.0, 0.0};
  }
  out.history = u;
  const double frep = (m.krep > 0.0) ? repulsion_force(m.krep, h_eff) : 0.0;
  const Vec3 ftan = flub_t + fc_t;
  out.force = (flub_n + fc_n + frep) * n + ftan;
  const Vec3 nxft = cross(n, ftan);
  Vec3 pump{0.0, 0.0, 0.0};
  if (res.pump > 0.0) {
    const Vec3 dw = wi - wj;
    pump = (-m.pi_eta * res.pump) * (dw - dot(dw, n) * n);
  }
  out.torque_i = pump - m.ai * nxft;
  out.torque_j = -1.0 * (pump + m.aj * nxft);
  return out;
}


template <class L> void check_log_positive()
{
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  for (int trial = 0; trial < 2000; trial++) {
    double x[L::WIDTH], got[L::WIDTH];
    for (double &xk : x) xk = std::pow(10.0, exponent(gen));
    if (trial == 0) {    // the ends of the mantissa's range and exact powers of two
      x[0] = 1.0;
      x[1] = std::sqrt(0.5);
      x[2] = std::sqrt(2.0);
      x[3] = 0.25;
    }
    values_of_lanes(log_positive(lanes_of_values<L>(x)), got);
    for (int k = 0; k < L::WIDTH; k++) {
      const double want = log_positive(x[k]);
      EXPECT_NEAR(got[k], want, 2.3e-16 * std::max(1.0, std::fabs(want))) << "x = " << x[k];
      EXPECT_NEAR(got[k], std::log(x[k]), 4.5e-16 * std::max(1.0, std::fabs(want)))
          << "x = " << x[k];
    }
  }
}

template <class L> void check_transposes()
{
  constexpr int N = 4 * L::WIDTH;
  alignas(64) double rows[N], back[N];
  for (int k = 0; k < N; k++) rows[k] = 1.0 + k;
  L w;
  const Vec3L<L> a = rows_to_lanes(rows, &w);
  for (int k = 0; k < L::WIDTH; k++) {
    const Vec3 v = lane_of<L>(a, k);
    EXPECT_EQ(v.x, rows[4 * k]);
    EXPECT_EQ(v.y, rows[4 * k + 1]);
    EXPECT_EQ(v.z, rows[4 * k + 2]);
  }
  double wv[L::WIDTH];
  values_of_lanes(w, wv);
  for (int k = 0; k < L::WIDTH; k++) EXPECT_EQ(wv[k], rows[4 * k + 3]);
  lanes_to_rows(a, back, w);
  for (int k = 0; k < N; k++) EXPECT_EQ(back[k], rows[k]);
  lanes_to_rows(a, back);    // the fourth lane of each row is zero by default
  for (int k = 0; k < L::WIDTH; k++) EXPECT_EQ(back[4 * k + 3], 0.0);
}

// Pairs at gaps from overlapping to near h_max, sticking and sliding, in all
// lubrication levels, with and without repulsion and history increments.
template <class L> void check_lane_pair_forces()
{
  constexpr int W = L::WIDTH;
  std::mt19937 gen(314);
  const double ai = 0.43, aj = 0.6;    // unequal spheres: i and j play different parts
  const ResistanceCoefficients rc = resistance_coefficients(ai, aj, PumpForm::Seed);
  const double gaps[] = {-0.02, -1e-4, 5e-4, 0.002, 0.01, 0.045};
  int contacts = 0, sliding = 0, below_hmin = 0, lubricated = 0;
  for (const Lubrication level : {Lubrication::None, Lubrication::Squeeze, Lubrication::Full})
    for (const double krep : {0.0, 1e-6})
      for (const bool update_history : {true, false}) {
        LanePairModel m;
        m.ai = ai;
        m.aj = aj;
        m.hmin = 0.001;
        m.six_pi_eta = 6.0 * PI * 0.1;
        m.pi_eta = PI * 0.1;
        m.kn = 2e4;
        m.kt = 5714.285714;
        m.mu = 0.2;
        m.krep = krep;
        m.overlap_max = 0.015;
        m.dt = 1e-3;
        m.update_history = update_history;
        m.level = level;
        m.resistance = &rc;
        m.at_hmin = evaluate_resistance(rc, m.hmin, level);
        for (int trial = 0; trial < 100; trial++) {
          Vec3 del[W], vr[W], wi[W], wj[W], u[W], wsum[W], dw[W];
          double rsq[W];
          for (int k = 0; k < W; k++) {
            Vec3 n = random_vec3(gen, 1.0);
            n = (1.0 / std::sqrt(dot(n, n))) * n;
            const double h = gaps[std::uniform_int_distribution<int>(0, 5)(gen)];
            del[k] = (ai + aj + h) * n;
            rsq[k] = dot(del[k], del[k]);
            vr[k] = random_vec3(gen, 0.5);
            wi[k] = random_vec3(gen, 1.0);
            wj[k] = random_vec3(gen, 1.0);
            // histories from far below to far above the Coulomb cap's length
            u[k] = random_vec3(gen, std::pow(10.0, std::uniform_real_distribution<double>(-6.0, -1.0)(gen)));
            wsum[k] = ai * wi[k] + aj * wj[k];
            dw[k] = wi[k] - wj[k];
            contacts += (h < 0.0);
            below_hmin += (h > 0.0 && h < m.hmin);
            lubricated += (h > m.hmin);
            sliding += (h < 0.0) && (m.kt * std::sqrt(dot(u[k], u[k])) > m.mu * m.kn * -h);
          }
          LanePairsOf<L> pairs;
          pairs.del = lanes_of_vec3<L>(del);
          pairs.rsq = lanes_of_values<L>(rsq);
          pairs.vr = lanes_of_vec3<L>(vr);
          pairs.wsum = lanes_of_vec3<L>(wsum);
          pairs.dw = lanes_of_vec3<L>(dw);
          pairs.history = lanes_of_vec3<L>(u);
          const LanePairResultsOf<L> out = lane_pair_forces(pairs, m);
          const int contact_lanes = lanes_of(out.contact), deep_lanes = lanes_of(out.too_deep);
          double h_lanes[W];
          values_of_lanes(out.h, h_lanes);
          for (int k = 0; k < W; k++) {
            const OnePair want = one_pair(del[k], vr[k], wi[k], wj[k], u[k], m);
            EXPECT_EQ((contact_lanes >> k) & 1, want.contact ? 1 : 0) << "trial " << trial;
            const double h = std::sqrt(rsq[k]) - (ai + aj);
            EXPECT_NEAR(h_lanes[k], h, 1e-15);
            EXPECT_EQ((deep_lanes >> k) & 1, (-h > m.overlap_max) ? 1 : 0);
            expect_close(lane_of<L>(out.force, k), want.force, 1e-12, "force", trial);
            expect_close(lane_of<L>(out.torque_i, k), want.torque_i, 1e-12, "torque_i", trial);
            expect_close(lane_of<L>(out.torque_j, k), want.torque_j, 1e-12, "torque_j", trial);
            expect_close(lane_of<L>(out.history, k), want.history, 1e-12, "history", trial);
          }
        }
      }
  // every regime was met, sticking and sliding contacts among them
  EXPECT_GT(contacts, 125 * W);
  EXPECT_GT(sliding, 25 * W);
  EXPECT_LT(sliding, contacts - 25 * W);
  EXPECT_GT(below_hmin, 75 * W);
  EXPECT_GT(lubricated, 250 * W);
}

}    // namespace

#endif
