// Unit tests of pair_forces() of lubcontact_kernels.h, the whole model of
// one pair: as doubles against an independent long-double transcription of
// docs/physics.rst (resistances from reference_series.h, contact and
// repulsion written out here), and as a Batch, lane by lane, against the
// doubles.

#include "lubcontact_kernels.h"
#include "reference_series.h"
#include "unit_random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace LubContact;

namespace {

typedef long double ld;

struct V3 {
  ld x, y, z;
};
V3 operator+(V3 a, V3 b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V3 operator-(V3 a, V3 b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3 operator*(ld s, V3 a)
{
  return {s * a.x, s * a.y, s * a.z};
}
ld dotl(V3 a, V3 b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
V3 crossl(V3 a, V3 b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V3 wide(const Vec3 &a)
{
  return {a.x, a.y, a.z};
}

struct Reference {
  V3 force, torque_i, torque_j, history;
  bool contact;
};

/* The notes' model of one pair, from the spheres' radii, relative position,
   velocities and spins, and the history before the step:
     h = |x_i - x_j| - a_i - a_j, h_eff = max(h, h_min), n = (x_i - x_j)/r
     F_lub = -6 pi eta [a_sq (v.n) n + a_sh v_t],   v_t = (I - nn) v - (a_i w_i + a_j w_j) x n
     T_pump = -pi eta a_pu (I - nn)(w_i - w_j)     (each a the mean of the two sides)
     contact (h < 0): F_n = k_n |h| n, F_t = -k_t u capped at mu F_n, u turned into the
       tangent plane at its length and incremented by v_t dt
     F_rep = k_rep h_eff^(-5/4) n
     T_i = T_pump - a_i n x F_t,total,  T_j = -T_pump - a_j n x F_t,total            */
Reference reference_pair(ld ai, ld aj, V3 del, V3 vr, V3 wi, V3 wj, V3 u, const PairCoefficients &c,
                         Lubrication level, PumpForm form, Series series, ld dt,
                         bool update_history, ShearVelocity shear_velocity = ShearVelocity::Surface,
                         bool lubricate_overlaps = true)
{
  using namespace reference;
  Reference out;
  const ld r = std::sqrt(dotl(del, del));
  const ld h = r - ai - aj;
  const ld h_eff = std::max(h, static_cast<ld>(c.hmin));
  const V3 n = (1.0L / r) * del;
  const V3 vt = vr - dotl(vr, n) * n - crossl(ai * wi + aj * wj, n);
  const ld di = 2 * ai, dj = 2 * aj;
  ld sq = 0, sh = 0, pu = 0;
  const bool jo = (series == Series::JeffreyOnishi);
  if (level != Lubrication::None)
    sq = jo ? ref_squeeze_jo(di, dj, h_eff)
            : 0.5L * (ref_squeeze(di, dj, h_eff) + ref_squeeze(dj, di, h_eff));
  if (level == Lubrication::Full) {
    sh = jo ? ref_shear_jo(di, dj, h_eff)
            : 0.5L * (ref_shear(di, dj, h_eff) + ref_shear(dj, di, h_eff));
    pu = (form == PumpForm::Seed) ? 0.5L *
            (di * di * di * ref_pump_seed(di, dj, h_eff) +
             dj * dj * dj * ref_pump_seed(dj, di, h_eff))
                                  : 0.5L *
            (di * di * di * ref_pump_kk(di, dj, h_eff) + dj * dj * dj * ref_pump_kk(dj, di, h_eff));
  }
  if (h < 0 && !lubricate_overlaps) sq = sh = pu = 0;
  const ld six_pi_eta = 6 * PI_L * c.eta;
  const V3 v_shear = (shear_velocity == ShearVelocity::Surface) ? vt : vr - dotl(vr, n) * n;
  V3 ft = (-six_pi_eta * sh) * v_shear;
  ld fn = -six_pi_eta * sq * dotl(vr, n);
  out.contact = h < 0;
  out.history = {0, 0, 0};
  if (out.contact) {
    fn += c.kn * -h;
    if (update_history) {
      const ld length = std::sqrt(dotl(u, u));
      const V3 in_plane = u - dotl(u, n) * n;
      const ld left = std::sqrt(dotl(in_plane, in_plane));
      u = (left > 0) ? (length / left) * in_plane : in_plane;
      u = u + dt * vt;
    }
    V3 fc_t = (-static_cast<ld>(c.kt)) * u;
    const ld cap = c.mu * c.kn * -h, size = std::sqrt(dotl(fc_t, fc_t));
    if (size > cap) {
      fc_t = (cap / size) * fc_t;
      u = (cap / size) * u;
    }
    ft = ft + fc_t;
    out.history = u;
  }
  if (c.krep > 0) fn += c.krep * std::pow(h_eff, -1.25L);
  out.force = fn * n + ft;
  const V3 dw = wi - wj;
  const V3 pump = (-PI_L * c.eta * pu) * (dw - dotl(dw, n) * n);
  out.torque_i = pump - ai * crossl(n, ft);
  out.torque_j = (-1.0L) * (pump + aj * crossl(n, ft));
  return out;
}

void expect_close(const Vec3 &got, const V3 &want, double tol, const char *what, int trial)
{
  const double scale = std::max(1e-3, static_cast<double>(std::sqrt(dotl(want, want))));
  EXPECT_NEAR(got.x, static_cast<double>(want.x), tol * scale) << what << ", trial " << trial;
  EXPECT_NEAR(got.y, static_cast<double>(want.y), tol * scale) << what << ", trial " << trial;
  EXPECT_NEAR(got.z, static_cast<double>(want.z), tol * scale) << what << ", trial " << trial;
}

const PairCoefficients BASE = {0.1, 0.001, 0.05, 2e4, 5714.285714, 0.2, 0.0};
const double GAPS[] = {-0.02, -1e-4, 5e-4, 0.002, 0.01, 0.045};

// A random pair at one of GAPS: unequal spheres (i and j play different
// parts), velocities, spins, and a history from far below to far above the
// Coulomb cap's length.
struct RandomPair {
  double ai, aj;
  Vec3 del, vr, wi, wj, u;
  PairState<double> state() const
  {
    return {del, dot(del, del), vr, ai * wi + aj * wj, wi - wj, u};
  }
};

RandomPair random_pair(std::mt19937 &gen, double ai, double aj)
{
  RandomPair p;
  p.ai = ai;
  p.aj = aj;
  Vec3 n = random_vec3(gen, 1.0);
  n = (1.0 / std::sqrt(dot(n, n))) * n;
  const double h = GAPS[std::uniform_int_distribution<int>(0, 5)(gen)];
  p.del = (ai + aj + h) * n;
  p.vr = random_vec3(gen, 0.5);
  p.wi = random_vec3(gen, 1.0);
  p.wj = random_vec3(gen, 1.0);
  p.u = random_vec3(gen, std::pow(10.0, std::uniform_real_distribution<double>(-6.0, -1.0)(gen)));
  return p;
}

PairStep step_of(Lubrication level, PumpForm form, bool update_history,
                 Series series = Series::JeffreyOnishi,
                 ShearVelocity shear_velocity = ShearVelocity::Surface,
                 bool lubricate_overlaps = true, GapScale gap_scale = GapScale::Absolute)
{
  PairStep step = default_pair_step();
  step.level = level;
  step.form = form;
  step.series = series;
  step.shear_velocity = shear_velocity;
  step.lubricate_overlaps = lubricate_overlaps;
  step.dt = 1e-3;
  step.update_history = update_history;
  step.gap_scale = gap_scale;
  return step;
}

PairModel model_of(const PairCoefficients &c, double ai, double aj, const PairStep &step)
{
  PairModel m;
  set_coefficients(m, c, step);
  set_radii(m, ai, aj, step);
  return m;
}

}    // namespace

// Every regime (touching and sliding or sticking, inside h_min, lubricated),
// every lubrication level, pump form and series, with and without repulsion
// and the history's increment.
TEST(PairForces, MatchTheNotesTranscription)
{
  std::mt19937 gen(314);
  int contacts = 0, sliding = 0, below_hmin = 0, lubricated = 0, trial = 0;
  for (const Lubrication level : {Lubrication::None, Lubrication::Squeeze, Lubrication::Full})
    for (const PumpForm form : {PumpForm::Seed, PumpForm::KimKarrila})
      for (const Series series : {Series::Paper, Series::JeffreyOnishi})
        for (const double krep : {0.0, 1e-6})
          for (const bool update_history : {true, false}) {
            PairCoefficients c = BASE;
            c.krep = krep;
            const PairStep step = step_of(level, form, update_history, series);
            const PairModel m = model_of(c, 0.43, 0.6, step);
            for (int k = 0; k < 100; k++, trial++) {
              const RandomPair p = random_pair(gen, 0.43, 0.6);
              const PairResult<double> got = pair_forces(p.state(), m, step);
              const Reference want =
                  reference_pair(p.ai, p.aj, wide(p.del), wide(p.vr), wide(p.wi), wide(p.wj),
                                 wide(p.u), c, level, form, series, step.dt, update_history);
              EXPECT_EQ(got.contact, want.contact) << "trial " << trial;
              expect_close(got.force, want.force, 1e-11, "force", trial);
              expect_close(got.torque_i, want.torque_i, 1e-11, "torque_i", trial);
              expect_close(got.torque_j, want.torque_j, 1e-11, "torque_j", trial);
              expect_close(got.history, want.history, 1e-11, "history", trial);
              const double h = std::sqrt(dot(p.del, p.del)) - p.ai - p.aj;
              EXPECT_EQ(got.too_deep, -h > 0.1 * 2 * 0.43);
              contacts += (h < 0.0);
              below_hmin += (h > 0.0 && h < c.hmin);
              lubricated += (h > c.hmin);
              sliding += (h < 0.0) && (c.kt * std::sqrt(dot(p.u, p.u)) > c.mu * c.kn * -h);
            }
          }
  EXPECT_GT(contacts, 1000);
  EXPECT_GT(sliding, 200);
  EXPECT_LT(sliding, contacts - 200);
  EXPECT_GT(below_hmin, 600);
  EXPECT_GT(lubricated, 2000);
}

// The diagnostic options: the shear lubrication on the centres' relative
// velocity, and no lubrication on overlapping pairs.
TEST(PairForces, OptionsMatchTheNotesTranscription)
{
  std::mt19937 gen(21);
  int changed = 0, trial = 0;
  for (const ShearVelocity shear : {ShearVelocity::Surface, ShearVelocity::Centre})
    for (const bool overlaps : {true, false}) {
      const PairStep step =
          step_of(Lubrication::Full, PumpForm::Seed, true, Series::Paper, shear, overlaps);
      const PairStep plain = step_of(Lubrication::Full, PumpForm::Seed, true);
      const PairModel m = model_of(BASE, 0.43, 0.6, step);
      for (int k = 0; k < 200; k++, trial++) {
        const RandomPair p = random_pair(gen, 0.43, 0.6);
        const PairResult<double> got = pair_forces(p.state(), m, step);
        const Reference want = reference_pair(
            p.ai, p.aj, wide(p.del), wide(p.vr), wide(p.wi), wide(p.wj), wide(p.u), BASE,
            Lubrication::Full, PumpForm::Seed, Series::Paper, step.dt, true, shear, overlaps);
        // (the torques cancel more with the centres' velocity: 1e-10 of their size)
        expect_close(got.force, want.force, 1e-11, "force", trial);
        expect_close(got.torque_i, want.torque_i, 1e-10, "torque_i", trial);
        expect_close(got.torque_j, want.torque_j, 1e-10, "torque_j", trial);
        const PairResult<double> base = pair_forces(p.state(), m, plain);
        changed += (dot(got.force - base.force, got.force - base.force) > 0.0);
      }
    }
  EXPECT_GT(changed, 300);    // the options change the forces (of 600 non-default trials)
}

// gap_scale diameter: h_min and h_max are multiples of the pair's harmonic-mean
// diameter 2 d_i d_j / (d_i + d_j), so the forces are those of the absolute
// lengths h_min d_ij and h_max d_ij.
TEST(PairForces, GapScaleDiameterIsTheAbsoluteModelAtScaledLengths)
{
  const double ai = 0.3, aj = 0.35, dij = 2.0 * (2 * ai) * (2 * aj) / (2 * ai + 2 * aj);
  EXPECT_DOUBLE_EQ(pair_gap_length(0.001, ai, aj, GapScale::PairDiameter), 0.001 * dij);
  EXPECT_EQ(pair_gap_length(0.001, ai, aj, GapScale::Absolute), 0.001);
  EXPECT_DOUBLE_EQ(pair_gap_length(0.05, 0.5, 0.5, GapScale::PairDiameter), 0.05);
  const PairStep scaled = step_of(Lubrication::Full, PumpForm::Seed, true, Series::JeffreyOnishi,
                                  ShearVelocity::Surface, true, GapScale::PairDiameter);
  const PairStep absolute = step_of(Lubrication::Full, PumpForm::Seed, true);
  const PairModel m = model_of(BASE, ai, aj, scaled);
  EXPECT_DOUBLE_EQ(m.hmin, BASE.hmin * dij);
  EXPECT_DOUBLE_EQ(m.hmax, BASE.hmax * dij);
  PairCoefficients at_lengths = BASE;
  at_lengths.hmin *= dij;
  at_lengths.hmax *= dij;
  const PairModel plain = model_of(BASE, ai, aj, absolute);
  std::mt19937 gen(77);
  for (int trial = 0; trial < 200; trial++) {
    RandomPair p = random_pair(gen, ai, aj);
    if (trial % 2) {    // between the scaled h_min and the absolute one
      const Vec3 n = (1.0 / std::sqrt(dot(p.del, p.del))) * p.del;
      p.del = (ai + aj + 0.8e-3) * n;
    }
    const PairResult<double> got = pair_forces(p.state(), m, scaled);
    const Reference want = reference_pair(p.ai, p.aj, wide(p.del), wide(p.vr), wide(p.wi),
                                          wide(p.wj), wide(p.u), at_lengths, Lubrication::Full,
                                          PumpForm::Seed, Series::JeffreyOnishi, scaled.dt, true);
    expect_close(got.force, want.force, 1e-11, "force", trial);
    expect_close(got.torque_i, want.torque_i, 1e-11, "torque_i", trial);
    if (trial % 2) {    // absolute: regularised at h_min 1e-3, a weaker squeeze
      const PairResult<double> regularised = pair_forces(p.state(), plain, absolute);
      EXPECT_GT(std::fabs(got.flub_n), 1.2 * std::fabs(regularised.flub_n)) << trial;
    }
  }
}

// gap_kind(), by which the pair style orders its neighbours, tells apart the
// regimes pair_forces() takes, at the pair's gap lengths in both gap scales.
TEST(GapKind, TheRegimesOfPairForcesInBothGapScales)
{
  const double ai = 0.3, aj = 0.35;    // d_ij 0.646: the scaled lengths differ
  PairCoefficients c = BASE;
  c.krep = 1e-6;
  std::mt19937 gen(5);
  for (const GapScale scale : {GapScale::Absolute, GapScale::PairDiameter}) {
    const PairStep step = step_of(Lubrication::Full, PumpForm::Seed, false, Series::JeffreyOnishi,
                                  ShearVelocity::Surface, true, scale);
    const PairModel m = model_of(c, ai, aj, step);
    const double at_hmin = repulsion_force(c.krep, m.hmin);
    int count[4] = {0, 0, 0, 0};
    for (int trial = 0; trial < 2000; trial++) {
      RandomPair p = random_pair(gen, ai, aj);
      const Vec3 n = (1.0 / std::sqrt(dot(p.del, p.del))) * p.del;
      // h in [-0.01, 1.2 h_max], h_min's neighbourhood sampled finely
      const double h = (trial % 2)
          ? std::uniform_real_distribution<double>(-0.01, 1.2 * m.hmax)(gen)
          : std::uniform_real_distribution<double>(0.0, 3.0 * m.hmin)(gen);
      p.del = (ai + aj + h) * n;
      const double rsq = dot(p.del, p.del);
      const int kind = gap_kind(rsq, ai, aj, c.hmin, c.hmax, scale);
      const PairResult<double> got = pair_forces(p.state(), m, step);
      EXPECT_EQ(kind == TOUCHING, static_cast<bool>(got.contact)) << trial << " h " << h;
      EXPECT_EQ(kind <= WITHIN_HMIN, got.frep == at_hmin) << trial << " h " << h;
      EXPECT_EQ(kind == BEYOND, got.h >= m.hmax) << trial << " h " << h;
      count[kind]++;
    }
    for (int k = 0; k < 4; k++) EXPECT_GT(count[k], 100) << k;
  }
  // between the scaled h_min (0.646e-3) and the absolute one: within h_max
  // in the scale diameter, within h_min in the absolute one
  const double rsq = (ai + aj + 0.8e-3) * (ai + aj + 0.8e-3);
  EXPECT_EQ(gap_kind(rsq, ai, aj, c.hmin, c.hmax, GapScale::PairDiameter), WITHIN_HMAX);
  EXPECT_EQ(gap_kind(rsq, ai, aj, c.hmin, c.hmax, GapScale::Absolute), WITHIN_HMIN);
}

// legacy_spin_offset: lubricate/poly adds half the tilt rate where minus the
// flow's spin belongs, so for xy shear at rate g in a box of height L_y the
// spins are offset by g (L_y - 1) / 2 about z.
TEST(LegacySpinOffset, HalfTheTiltRateLessTheFlowsSpin)
{
  const double g = 0.01, ly = 7.7, lz = 7.7;
  const double h_rate[6] = {0.0, 0.0, 0.0, 0.0, 0.0, g * ly};
  const Vec3 xy = legacy_spin_offset(h_rate, ly, lz);
  EXPECT_DOUBLE_EQ(xy.z, 0.5 * g * (ly - 1.0));
  EXPECT_EQ(xy.x, 0.0);
  EXPECT_EQ(xy.y, 0.0);
  const double xz_yz[6] = {0.0, 0.0, 0.0, g * lz, g * lz, 0.0};
  const Vec3 other = legacy_spin_offset(xz_yz, ly, lz);
  EXPECT_DOUBLE_EQ(other.x, 0.5 * g * (lz - 1.0));     // u_y = g z: flow spin -g/2 about x
  EXPECT_DOUBLE_EQ(other.y, -0.5 * g * (lz - 1.0));    // u_x = g z: flow spin +g/2 about y
  const double none[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(legacy_spin_offset(none, ly, lz).z, 0.0);
}

// The offset acts as if both spheres spun faster by it, in the shear
// lubrication only: the contact and the pump are those without it.
TEST(LegacySpinOffset, ActsOnTheShearLubricationOnly)
{
  std::mt19937 gen(5);
  PairStep offset_step = step_of(Lubrication::Full, PumpForm::Seed, false);
  const PairStep plain = offset_step;
  const Vec3 spin{0.01, -0.02, 0.03};
  offset_step.lubrication_spin_offset = spin;
  const PairModel m = model_of(BASE, 0.43, 0.6, plain);
  int lubricated = 0, touching = 0;
  for (int trial = 0; trial < 400; trial++) {
    RandomPair p = random_pair(gen, 0.43, 0.6);
    const PairResult<double> got = pair_forces(p.state(), m, offset_step);
    const PairResult<double> without = pair_forces(p.state(), m, plain);
    RandomPair spun = p;
    spun.wi = spun.wi + spin;
    spun.wj = spun.wj + spin;
    const PairResult<double> faster = pair_forces(spun.state(), m, plain);
    expect_close(got.flub_t, wide(faster.flub_t), 1e-14, "shear lubrication", trial);
    expect_close(got.fc_t, wide(without.fc_t), 0.0, "tangential contact", trial);
    EXPECT_EQ(got.flub_n, without.flub_n);
    lubricated += (got.h > 0.0);
    touching += (got.h < 0.0);
    if (got.h > 0.0) expect_close(got.torque_i, wide(faster.torque_i), 1e-13, "torque_i", trial);
  }
  EXPECT_GT(lubricated, 100);
  EXPECT_GT(touching, 50);
}

// Swapping i and j gives the opposite force and exchanges the torques.
TEST(PairForces, EqualAndOppositeUnderSwap)
{
  std::mt19937 gen(2);
  const PairStep step = step_of(Lubrication::Full, PumpForm::Seed, false);
  const PairModel mij = model_of(BASE, 0.43, 0.6, step), mji = model_of(BASE, 0.6, 0.43, step);
  for (int trial = 0; trial < 200; trial++) {
    const RandomPair p = random_pair(gen, 0.43, 0.6);
    const PairState<double> ij = p.state();
    const PairState<double> ji = {(-1.0) * ij.del, ij.rsq,         (-1.0) * ij.vr,
                                  ij.wsum,         (-1.0) * ij.dw, (-1.0) * ij.history};
    const PairResult<double> a = pair_forces(ij, mij, step), b = pair_forces(ji, mji, step);
    const V3 minus_force = wide((-1.0) * b.force);
    expect_close(a.force, minus_force, 1e-14, "force", trial);
    expect_close(a.torque_i, wide(b.torque_j), 1e-14, "torque_i", trial);
    expect_close(a.torque_j, wide(b.torque_i), 1e-14, "torque_j", trial);
  }
}

#if LUBCONTACT_BATCH_WIDTH > 0

namespace {

Vec3Of<Batch> batch_of(const Vec3 *a)
{
  Vec3Of<Batch> b;
  for (int k = 0; k < BATCH_WIDTH; k++) {
    b.x[k] = a[k].x;
    b.y[k] = a[k].y;
    b.z[k] = a[k].z;
  }
  return b;
}

Vec3 lane(const Vec3Of<Batch> &a, int k)
{
  return {a.x[k], a.y[k], a.z[k]};
}

}    // namespace

// The SIMD form: each lane of pair_forces<Batch> is pair_forces<double> of
// its pair to rounding, whatever the other lanes' regimes.
TEST(PairForcesBatch, EachLaneEqualsTheDoubles)
{
  std::mt19937 gen(7);
  for (const Lubrication level : {Lubrication::None, Lubrication::Squeeze, Lubrication::Full})
    for (const double krep : {0.0, 1e-6})
      for (const bool update_history : {true, false}) {
        PairCoefficients c = BASE;
        c.krep = krep;
        const PairStep step =
            step_of(level, PumpForm::KimKarrila, update_history, Series::JeffreyOnishi);
        const PairModel m = model_of(c, 0.43, 0.6, step);
        for (int trial = 0; trial < 200; trial++) {
          PairState<double> one[BATCH_WIDTH];
          Vec3 del[BATCH_WIDTH], vr[BATCH_WIDTH], wsum[BATCH_WIDTH], dw[BATCH_WIDTH],
              u[BATCH_WIDTH];
          PairState<Batch> pairs;
          for (int k = 0; k < BATCH_WIDTH; k++) {
            one[k] = random_pair(gen, 0.43, 0.6).state();
            del[k] = one[k].del;
            vr[k] = one[k].vr;
            wsum[k] = one[k].wsum;
            dw[k] = one[k].dw;
            u[k] = one[k].history;
            pairs.rsq[k] = one[k].rsq;
          }
          pairs.del = batch_of(del);
          pairs.vr = batch_of(vr);
          pairs.wsum = batch_of(wsum);
          pairs.dw = batch_of(dw);
          pairs.history = batch_of(u);
          const PairResult<Batch> got = pair_forces(pairs, m, step);
          for (int k = 0; k < BATCH_WIDTH; k++) {
            const PairResult<double> want = pair_forces(one[k], m, step);
            EXPECT_EQ(got.contact[k] != 0, want.contact);
            EXPECT_EQ(got.too_deep[k] != 0, want.too_deep);
            EXPECT_EQ(got.h[k], want.h);
            expect_close(lane(got.force, k), wide(want.force), 1e-14, "force", trial);
            expect_close(lane(got.torque_i, k), wide(want.torque_i), 1e-14, "torque_i", trial);
            expect_close(lane(got.torque_j, k), wide(want.torque_j), 1e-14, "torque_j", trial);
            expect_close(lane(got.history, k), wide(want.history), 1e-14, "history", trial);
          }
        }
      }
}

// The logarithm of a Batch is that of its doubles, lane by lane, to the bit.
TEST(PairForcesBatch, LogPositiveLaneByLane)
{
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  for (int trial = 0; trial < 2000; trial++) {
    Batch x;
    for (int k = 0; k < BATCH_WIDTH; k++) x[k] = std::pow(10.0, exponent(gen));
    if (trial == 0) {    // the ends of the mantissa's range and exact powers of two
      x[0] = std::sqrt(0.5);
      x[1] = std::sqrt(2.0);
      if (BATCH_WIDTH > 2) x[2] = 0.25;
    }
    const Batch got = log_positive(x);
    for (int k = 0; k < BATCH_WIDTH; k++) EXPECT_EQ(got[k], log_positive(x[k])) << "x = " << x[k];
  }
}

#endif
