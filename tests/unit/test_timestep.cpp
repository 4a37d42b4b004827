// Unit tests of critical_timestep() in lubcontact_kernels.h, including a check
// against the actual explicit integrator LAMMPS uses (fix nve velocity Verlet,
// with the damping force evaluated from the half-step velocity), and of the
// estimate of a type pair built on it, stable_timestep() of lubcontact_timestep.h.

#include "lubcontact_kernels.h"
#include "lubcontact_timestep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace LubContact;

namespace {

/* Damped oscillator m x'' = -k x - c v integrated as LAMMPS does:
     initial_integrate:  v += dt/2 f/m;  x += dt v
     force:              f = -k x - c v     (v is the half-step velocity here)
     final_integrate:    v += dt/2 f/m                                       */
struct Oscillator {
  double m, k, c, dt;
  double x, v, f;
  void setup(double x0, double v0)
  {
    x = x0;
    v = v0;
    f = -k * x - c * v;
  }
  void step()
  {
    v += 0.5 * dt * f / m;
    x += dt * v;
    f = -k * x - c * v;
    v += 0.5 * dt * f / m;
  }
};

struct RunResult {
  double max_amp;    // max over the run of |x|/X + |v|/Vs
  double final_amp;
  long steps;    // steps done (stops early once it has blown up)
};

// Amplitude measured in the oscillator's natural scales.
RunResult run(double m, double k, double c, double dt, long nsteps, double blowup = 1e12)
{
  Oscillator o{m, k, c, dt, 0, 0, 0};
  const double omega = (k > 0) ? std::sqrt(k / m) : 1.0;
  if (k > 0)
    o.setup(1.0, 0.0);
  else
    o.setup(0.0, 1.0);    // no spring: only the velocity matters
  // |x| + |v|/omega with a spring; |v| without one (x then just coasts to rest)
  auto amp = [&]() {
    return (k > 0) ? std::fabs(o.x) + std::fabs(o.v) / omega : std::fabs(o.v);
  };
  RunResult r{amp(), 0.0, 0};
  for (long s = 0; s < nsteps; s++) {
    o.step();
    const double a = amp();
    r.max_amp = std::max(r.max_amp, a);
    r.steps = s + 1;
    if (!(a < blowup)) break;
  }
  r.final_amp = amp();
  return r;
}

/* One-step map of the integrator on its full state (x, v, f), obtained by
   running step() on the three unit states.  f is a function of the new x and
   of the half-step velocity, so the map has rank 2: one eigenvalue is 0 and
   the other two solve lambda^2 - tr lambda + s2 = 0, s2 the sum of the
   principal 2x2 minors.  Returns the spectral radius.                      */
struct Mat3 {
  double a[3][3];
};

Mat3 one_step_matrix(double m, double k, double c, double dt)
{
  Mat3 M;
  for (int j = 0; j < 3; j++) {
    Oscillator o{m, k, c, dt, 0, 0, 0};
    o.x = (j == 0);
    o.v = (j == 1);
    o.f = (j == 2);
    o.step();
    M.a[0][j] = o.x;
    M.a[1][j] = o.v;
    M.a[2][j] = o.f;
  }
  return M;
}

double det3(const Mat3 &M)
{
  const double(*a)[3] = M.a;
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
      a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
      a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

double spectral_radius(double m, double k, double c, double dt)
{
  const Mat3 M = one_step_matrix(m, k, c, dt);
  const double(*a)[3] = M.a;
  // the map really has rank 2 (det relative to its natural scale)
  double scale = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) scale = std::max(scale, std::fabs(a[i][j]));
  EXPECT_LT(std::fabs(det3(M)), 1e-13 * scale * scale * scale);
  const double tr = a[0][0] + a[1][1] + a[2][2];
  const double s2 = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) +
      (a[0][0] * a[2][2] - a[0][2] * a[2][0]) + (a[1][1] * a[2][2] - a[1][2] * a[2][1]);
  const double disc = tr * tr - 4.0 * s2;
  if (disc < 0.0) return std::sqrt(s2);    // complex pair, |lambda|^2 = s2
  return 0.5 * (std::fabs(tr) + std::sqrt(disc));
}

// Largest dt at which the integrator's one-step map is not expanding.
double measured_stability_limit(double m, double k, double c, double guess)
{
  double lo = 0.5 * guess, hi = 1.5 * guess;
  const double tol = 1e-12;    // on rho - 1
  EXPECT_LT(spectral_radius(m, k, c, lo), 1.0 + tol);
  EXPECT_GT(spectral_radius(m, k, c, hi), 1.0 + tol);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * guess; it++) {
    const double mid = 0.5 * (lo + hi);
    if (spectral_radius(m, k, c, mid) > 1.0 + tol)
      hi = mid;
    else
      lo = mid;
  }
  return 0.5 * (lo + hi);
}

const double kZetas[] = {0.0, 0.05, 0.3, 0.7071, 1.0, 2.0, 10.0};

}    // namespace

/* ------------------------------------------------------------------------ */
/* closed-form limits                                                        */

TEST(CriticalTimestep, UndampedIsTwoOverOmega)
{
  for (double m : {0.3, 1.0, 4.2}) {
    for (double k : {1.0, 2e4, 7.5e6}) {
      const double omega = std::sqrt(k / m);
      EXPECT_NEAR(critical_timestep(m, k, 0.0) * omega / 2.0, 1.0, 1e-15);
    }
  }
  EXPECT_DOUBLE_EQ(critical_timestep(2.0, 8.0, 0.0), 1.0);    // omega = 2
}

TEST(CriticalTimestep, CriticalDampingValue)
{
  // zeta = 1: (2/omega)(sqrt 2 - 1)
  const double m = 1.5, k = 600.0, omega = std::sqrt(k / m), c = 2.0 * m * omega;
  EXPECT_NEAR(critical_timestep(m, k, c) * omega / (2.0 * (std::sqrt(2.0) - 1.0)), 1.0, 1e-14);
}

TEST(CriticalTimestep, StrongDampingTendsToTwoMOverC)
{
  const double m = 0.8, k = 2e4, omega = std::sqrt(k / m);
  for (double zeta : {1e2, 1e3, 1e5}) {
    const double c = 2.0 * m * omega * zeta;
    const double ratio = critical_timestep(m, k, c) / (2.0 * m / c);
    // 2 zeta (sqrt(1+zeta^2) - zeta) = 1 - x/4 + x^2/8 - 5x^3/64 ..., x = 1/zeta^2
    const double x = 1.0 / (zeta * zeta);
    EXPECT_LT(ratio, 1.0);
    EXPECT_NEAR(ratio, 1.0 - 0.25 * x + 0.125 * x * x, 1e-13) << "zeta=" << zeta;
  }
}

TEST(CriticalTimestep, ZeroStiffnessWithDamping)
{
  EXPECT_DOUBLE_EQ(critical_timestep(0.8, 0.0, 3.2), 0.5);
  EXPECT_DOUBLE_EQ(critical_timestep(2.0, 0.0, 1e-3), 4e3);
  // continuous with a vanishingly soft spring
  EXPECT_NEAR(critical_timestep(0.8, 1e-12, 3.2) / 0.5, 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(critical_timestep(1.0, 0.0, 0.0)));
}

TEST(CriticalTimestep, MonotoneDecreasingInDamping)
{
  const double m = 1.0, k = 2e4;
  double prev = critical_timestep(m, k, 0.0);
  for (double c = 1e-6; c < 1e8; c *= 1.25) {
    const double dt = critical_timestep(m, k, c);
    EXPECT_LT(dt, prev) << "c=" << c;
    EXPECT_GT(dt, 0.0);
    EXPECT_LE(dt, 2.0 * m / c * (1.0 + 1e-15));    // never above the damping limit
    prev = dt;
  }
}

/* ------------------------------------------------------------------------ */
/* against the actual integrator                                             */

TEST(CriticalTimestep, VerletBoundedJustBelowGrowsJustAbove)
{
  const double m = 1.3, k = 2e4, omega = std::sqrt(k / m);
  const long N = 200000;
  for (double zeta : kZetas) {
    const double c = 2.0 * m * omega * zeta;
    const double dtc = critical_timestep(m, k, c);
    for (double f : {0.95, 0.999}) {
      const RunResult r = run(m, k, c, f * dtc, N);
      EXPECT_EQ(r.steps, N);
      EXPECT_LT(r.max_amp, 10.0) << "zeta=" << zeta << " dt/dt_c=" << f;
      if (zeta > 0) { EXPECT_LT(r.final_amp, 1e-3) << "zeta=" << zeta << " dt/dt_c=" << f; }
    }
    for (double f : {1.001, 1.05}) {
      const RunResult r = run(m, k, c, f * dtc, N);
      EXPECT_GE(r.max_amp, 1e12) << "zeta=" << zeta << " dt/dt_c=" << f;
      EXPECT_LT(r.steps, N) << "zeta=" << zeta << " dt/dt_c=" << f;
    }
  }
}

TEST(CriticalTimestep, VerletZeroStiffness)
{
  const double m = 0.7, c = 5.0;
  const double dtc = critical_timestep(m, 0.0, c);
  const RunResult below = run(m, 0.0, c, 0.95 * dtc, 100000);
  EXPECT_LT(below.max_amp, 1.0 + 1e-12);
  EXPECT_LT(below.final_amp, 1e-10);
  const RunResult above = run(m, 0.0, c, 1.05 * dtc, 100000);
  EXPECT_GE(above.max_amp, 1e12);
}

// The stability boundary of the integrator's own one-step map coincides with
// the formula (to the bisection tolerance), over undamped to overdamped.
TEST(CriticalTimestep, MatchesMeasuredVerletBoundary)
{
  const double m = 1.3, k = 2e4, omega = std::sqrt(k / m);
  for (double zeta : {0.0, 0.05, 0.3, 0.7071, 1.0, 2.0, 10.0, 100.0}) {
    const double c = 2.0 * m * omega * zeta;
    const double dtc = critical_timestep(m, k, c);
    const double dtm = measured_stability_limit(m, k, c, dtc);
    EXPECT_NEAR(dtm / dtc, 1.0, 1e-8)
        << "zeta=" << zeta << " measured " << dtm << " formula " << dtc;
  }
  // and without a spring
  const double dtc0 = critical_timestep(m, 0.0, 3.0);
  EXPECT_NEAR(measured_stability_limit(m, 0.0, 3.0, dtc0) / dtc0, 1.0, 1e-8);
}

/* ------------------------------------------------------------------------ */
/* the estimate of a type pair (docs/pair_lubcontact.rst)                    */

namespace {

PairStep settings(Lubrication level = Lubrication::Full, GapScale scale = GapScale::Absolute)
{
  PairStep step = default_pair_step();
  step.level = level;
  step.dt = 1e-4;
  step.update_history = true;
  step.gap_scale = scale;
  return step;
}

// eta h_min h_max k_n k_t mu_p k_rep
PairCoefficients springs(double kn, double kt, double krep = 0.0)
{
  return {0.0, 1e-3, 0.05, kn, kt, 0.2, krep};
}

const double MI = 0.52, AI = 0.5, MJ = 1.43, AJ = 0.7;
const double MEFF = MI * MJ / (MI + MJ);

}    // namespace

TEST(StableTimestep, SpringsOnlyIsTheNormalSpringsVerletLimit)
{
  const TimestepLimit limit = stable_timestep(MI, AI, MJ, AJ, springs(2e4, 1e3), settings());
  EXPECT_EQ(limit.mode, TimestepMode::Normal);
  EXPECT_NEAR(limit.dt * std::sqrt(2e4 / MEFF) / 2.0, 1.0, 1e-14);
  EXPECT_STREQ(timestep_mode_name(limit.mode), "normal contact spring and squeeze lubrication");
}

TEST(StableTimestep, AStiffTangentialSpringLimitsThroughTheSurfaceMass)
{
  // a push at the surface of a solid sphere moves it 3.5 times as far as at its centre
  const double kt = 2e4;
  const TimestepLimit limit = stable_timestep(MI, AI, MJ, AJ, springs(2e4, kt), settings());
  EXPECT_EQ(limit.mode, TimestepMode::Tangential);
  EXPECT_NEAR(limit.dt * std::sqrt(3.5 * kt / MEFF) / 2.0, 1.0, 1e-14);
  EXPECT_STREQ(timestep_mode_name(limit.mode), "tangential spring and shear lubrication");
  EXPECT_STREQ(timestep_mode_name(TimestepMode::Rotation), "pump lubrication of rotations");
}

TEST(StableTimestep, TheRepulsionStiffensTheNormalMode)
{
  // the stiffness is -dF/dh of the repulsion at h_min, here by central differences
  const double krep = 1e-3, h = 1e-3, eps = 1e-9;
  const double stiffness =
      (repulsion_force(krep, h - eps) - repulsion_force(krep, h + eps)) / (2 * eps);
  const TimestepLimit limit = stable_timestep(MI, AI, MJ, AJ, springs(2e4, 1e3, krep), settings());
  EXPECT_EQ(limit.mode, TimestepMode::Normal);
  EXPECT_NEAR(limit.dt * std::sqrt((2e4 + stiffness) / MEFF) / 2.0, 1.0, 1e-6);
  EXPECT_LT(limit.dt, stable_timestep(MI, AI, MJ, AJ, springs(2e4, 1e3), settings()).dt);
}

TEST(StableTimestep, AViscousFluidLimitsThroughTheSqueezeDamping)
{
  PairCoefficients c = springs(2e4, 50.0);
  c.eta = 30.0;
  c.hmin = 1e-4;
  const TimestepLimit limit = stable_timestep(MI, AI, MJ, AJ, c, settings());
  EXPECT_EQ(limit.mode, TimestepMode::Normal);
  // heavily damped: just below 2 m / c
  const double damping = 6.0 * PI * c.eta *
      pair_resistance(AI, AJ, c.hmin, Lubrication::Full, PumpForm::Seed, Series::JeffreyOnishi)
          .squeeze;
  EXPECT_LT(limit.dt, 2.0 * MEFF / damping);
  EXPECT_GT(limit.dt, 0.99 * 2.0 * MEFF / damping);
  // a wider h_min, weaker damping, a longer step
  c.hmin = 4e-4;
  EXPECT_GT(stable_timestep(MI, AI, MJ, AJ, c, settings()).dt, 2.0 * limit.dt);
}

TEST(StableTimestep, WithoutLubricationTheViscosityDoesNotEnter)
{
  PairCoefficients c = springs(2e4, 1e3);
  const double dry = stable_timestep(MI, AI, MJ, AJ, c, settings(Lubrication::None)).dt;
  c.eta = 30.0;
  EXPECT_EQ(stable_timestep(MI, AI, MJ, AJ, c, settings(Lubrication::None)).dt, dry);
  EXPECT_LT(stable_timestep(MI, AI, MJ, AJ, c, settings(Lubrication::Squeeze)).dt, dry);
}

TEST(StableTimestep, TheSameFromEitherSphere)
{
  PairCoefficients c = springs(2e4, 5e3, 1e-4);
  c.eta = 1.0;
  for (Lubrication level : {Lubrication::None, Lubrication::Squeeze, Lubrication::Full}) {
    const TimestepLimit ij = stable_timestep(MI, AI, MJ, AJ, c, settings(level));
    const TimestepLimit ji = stable_timestep(MJ, AJ, MI, AI, c, settings(level));
    EXPECT_NEAR(ij.dt / ji.dt, 1.0, 1e-14);
    EXPECT_EQ(ij.mode, ji.mode);
  }
}

TEST(StableTimestep, GapScaleDiameterTakesThePairsHmin)
{
  PairCoefficients c = springs(2e4, 5e3, 1e-4);
  c.eta = 1.0;
  const TimestepLimit scaled =
      stable_timestep(MI, AI, MJ, AJ, c, settings(Lubrication::Full, GapScale::PairDiameter));
  c.hmin *= 4.0 * AI * AJ / (AI + AJ);
  const TimestepLimit absolute = stable_timestep(MI, AI, MJ, AJ, c, settings());
  EXPECT_NEAR(scaled.dt / absolute.dt, 1.0, 1e-14);
  EXPECT_EQ(scaled.mode, absolute.mode);
}
