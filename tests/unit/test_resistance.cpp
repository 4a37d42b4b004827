// Unit tests of the lubrication resistances in lubcontact_kernels.h.
//
// Reference values are transcribed independently, in long double, from
// docs/physics.rst section Lubrication, starting from the particle diameters
// (d_i, d_j) and the surface gap h; they never call the header's helpers.

#include "lubcontact_kernels.h"
#include "reference_series.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace LubContact;

namespace {

using namespace reference;

double rel(double got, ld want)
{
  return static_cast<double>(std::fabs((static_cast<ld>(got) - want) / want));
}

const double kRelTol = 1e-12;

// (d_i, d_j) pairs: beta = 1, 1.4, 1/1.4, plus an equal pair of another size
const double kDiam[][2] = {{1.0, 1.0}, {1.0, 1.4}, {1.4, 1.0}, {2.6, 2.6}};
// gaps as fractions of a_i
const double kGapOverA[] = {1e-4, 1e-3, 1e-2, 0.05};

}    // namespace

/* ------------------------------------------------------------------------ */
/* one-sided series against the independent transcription                    */

TEST(Series, SqueezeMatchesNotesTranscription)
{
  for (const auto &dd : kDiam) {
    for (double g : kGapOverA) {
      const double di = dd[0], dj = dd[1];
      const double a = di / 2.0, h = g * a;
      const double xi = h / a, L = std::log(1.0 / xi);
      const double got = squeeze_series(a, dj / di, xi, L);
      EXPECT_LT(rel(got, ref_squeeze(di, dj, h)), kRelTol)
          << "d_i=" << di << " d_j=" << dj << " h/a=" << g;
    }
  }
}

TEST(Series, ShearMatchesNotesTranscription)
{
  for (const auto &dd : kDiam) {
    for (double g : kGapOverA) {
      const double di = dd[0], dj = dd[1];
      const double a = di / 2.0, h = g * a;
      const double xi = h / a, L = std::log(1.0 / xi);
      const double got = shear_series(a, dj / di, xi, L);
      EXPECT_LT(rel(got, ref_shear(di, dj, h)), kRelTol)
          << "d_i=" << di << " d_j=" << dj << " h/a=" << g;
    }
  }
}

TEST(Series, PumpSeedMatchesNotesTranscription)
{
  for (const auto &dd : kDiam) {
    for (double g : kGapOverA) {
      const double di = dd[0], dj = dd[1];
      const double a = di / 2.0, h = g * a;
      const double xi = h / a, L = std::log(1.0 / xi);
      const double got = pump_series_seed(dj / di, xi, L);
      EXPECT_LT(rel(got, ref_pump_seed(di, dj, h)), kRelTol)
          << "d_i=" << di << " d_j=" << dj << " h/a=" << g;
    }
  }
}

TEST(Series, PumpKimKarrilaMatchesEq927)
{
  for (const auto &dd : kDiam) {
    for (double g : kGapOverA) {
      const double di = dd[0], dj = dd[1];
      const double a = di / 2.0, h = g * a;
      const double xi = h / a, L = std::log(1.0 / xi);
      const double got = pump_series_kim_karrila(dj / di, xi, L);
      EXPECT_LT(rel(got, ref_pump_kk(di, dj, h)), kRelTol)
          << "d_i=" << di << " d_j=" << dj << " h/a=" << g;
    }
  }
}

// Hand-evaluated numbers for beta = 1, xi = 1e-2 (a = 1), as a sanity check
// of the transcription itself: L = ln 100.
TEST(Series, EqualSpheresHandValues)
{
  const double L = std::log(100.0);
  // squeeze: 1/4/xi + 9/40 L + 9/336 xi L
  EXPECT_NEAR(squeeze_series(1.0, 1.0, 1e-2, L), 25.0 + 0.225 * L + 9.0 / 336.0 * 1e-2 * L, 1e-13);
  // shear: 4*5/(15*8) L + 0 (the xi L coefficient 16-45+58-45+16 vanishes)
  EXPECT_NEAR(shear_series(1.0, 1.0, 1e-2, L), L / 6.0, 1e-14);
  // seed pump: 5/40 L + 125/2000 xi L
  EXPECT_NEAR(pump_series_seed(1.0, 1e-2, L), 0.125 * L + 0.0625 * 1e-2 * L, 1e-14);
  // Kim & Karrila pump: 1/5 L + 94/500 xi L
  EXPECT_NEAR(pump_series_kim_karrila(1.0, 1e-2, L), 0.2 * L + 0.188 * 1e-2 * L, 1e-14);
}

/* ------------------------------------------------------------------------ */
/* classical limit                                                           */

// F = 6 pi eta a_sq V must tend to Reynolds' (3/2) pi eta a^2 V / h for two
// equal spheres; the relative excess is (9/10) xi ln(1/xi) + O(xi^2 ln xi).
TEST(Series, ReynoldsLimitEqualSpheres)
{
  const double eta = 0.1, V = 0.37;
  for (double a : {0.5, 0.7, 1.0}) {
    double prev = INFINITY;
    for (double xi : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
      const double h = xi * a;
      const Resistance r =
          pair_resistance(a, a, h, Lubrication::Full, PumpForm::Seed, Series::Paper);
      const ld F = 6.0L * PI_L * eta * r.squeeze * V;
      const ld F_reynolds = 1.5L * PI_L * eta * a * a * V / h;
      const double d = static_cast<double>(F / F_reynolds - 1.0L);
      EXPECT_GT(d, 0.0) << "a=" << a << " xi=" << xi;
      EXPECT_LT(d, prev) << "a=" << a << " xi=" << xi;    // shrinks with h
      prev = d;
      const double xiL = xi * std::log(1.0 / xi);
      // shrinks like h ln h with the right prefactor
      EXPECT_NEAR(d / xiL, 0.9, 0.15 * xi + 1e-9) << "a=" << a << " xi=" << xi;
      if (xi <= 1e-4) { EXPECT_LT(d, 1e-3) << "a=" << a << " xi=" << xi; }
    }
  }
}

/* ------------------------------------------------------------------------ */
/* symmetrised pair resistance                                               */

TEST(PairResistance, SymmetricUnderSwapBitwise)
{
  const double ai = 0.5, aj = 0.7;    // ratio 1.4
  for (double h : {1e-5, 5e-4, 1e-3, 1e-2, 0.03, 0.06}) {
    for (PumpForm form : {PumpForm::Seed, PumpForm::KimKarrila}) {
      for (Lubrication lev : {Lubrication::Squeeze, Lubrication::Full}) {
        for (Series series : {Series::Paper, Series::JeffreyOnishi}) {
          const Resistance r1 = pair_resistance(ai, aj, h, lev, form, series);
          const Resistance r2 = pair_resistance(aj, ai, h, lev, form, series);
          EXPECT_EQ(r1.squeeze, r2.squeeze) << "h=" << h;
          EXPECT_EQ(r1.shear, r2.shear) << "h=" << h;
          EXPECT_EQ(r1.pump, r2.pump) << "h=" << h;
        }
      }
    }
  }
}

// Unequal spheres: each coefficient is the mean of the two one-sided series
// (the notes' forms are not symmetric term by term, section 8).
TEST(PairResistance, UnequalIsMeanOfBothSides)
{
  const double di = 1.0;
  for (double dj : {1.4, 0.6, 3.0}) {
    const double ai = di / 2, aj = dj / 2;
    for (double g : kGapOverA) {
      const double h = g * ai;
      const ld sq = 0.5L * (ref_squeeze(di, dj, h) + ref_squeeze(dj, di, h));
      const ld sh = 0.5L * (ref_shear(di, dj, h) + ref_shear(dj, di, h));
      const ld pu_seed = 0.5L *
          (std::pow((ld) di, 3) * ref_pump_seed(di, dj, h) +
           std::pow((ld) dj, 3) * ref_pump_seed(dj, di, h));
      const ld pu_kk = 0.5L *
          (std::pow((ld) di, 3) * ref_pump_kk(di, dj, h) +
           std::pow((ld) dj, 3) * ref_pump_kk(dj, di, h));
      const Resistance rs =
          pair_resistance(ai, aj, h, Lubrication::Full, PumpForm::Seed, Series::Paper);
      const Resistance rk =
          pair_resistance(ai, aj, h, Lubrication::Full, PumpForm::KimKarrila, Series::Paper);
      EXPECT_LT(rel(rs.squeeze, sq), kRelTol) << "h/a=" << g;
      EXPECT_LT(rel(rs.shear, sh), kRelTol) << "h/a=" << g;
      EXPECT_LT(rel(rs.pump, pu_seed), kRelTol) << "h/a=" << g;
      EXPECT_LT(rel(rk.squeeze, sq), kRelTol) << "h/a=" << g;
      EXPECT_LT(rel(rk.shear, sh), kRelTol) << "h/a=" << g;
      EXPECT_LT(rel(rk.pump, pu_kk), kRelTol) << "h/a=" << g;
      // the leading, singular squeeze term is the symmetric a*^2/h; the rest is
      // O(ln(1/xi)) and so a fraction O(xi ln(1/xi)) of it
      const ld astar = ai * (ld) aj / (ai + (ld) aj);
      EXPECT_NEAR(static_cast<double>(rs.squeeze * h / (astar * astar)), 1.0,
                  1.5 * g * std::log(1.0 / g))
          << "h/a=" << g;
    }
  }
}

TEST(PairResistance, EqualSpheresEqualOneSidedSeries)
{
  for (double a : {0.5, 0.7, 1.3}) {
    for (double g : kGapOverA) {
      const double h = g * a;
      const double xi = h / a, L = -std::log(xi);
      const Resistance rs =
          pair_resistance(a, a, h, Lubrication::Full, PumpForm::Seed, Series::Paper);
      const Resistance rk =
          pair_resistance(a, a, h, Lubrication::Full, PumpForm::KimKarrila, Series::Paper);
      const double d3 = 8.0 * a * a * a;
      // the one-sided series (mean of two identical numbers), to round-off ...
      EXPECT_LT(rel(rs.squeeze, squeeze_series(a, 1.0, xi, L)), 1e-14);
      EXPECT_LT(rel(rs.shear, shear_series(a, 1.0, xi, L)), 1e-14);
      EXPECT_LT(rel(rs.pump, d3 * pump_series_seed(1.0, xi, L)), 1e-14);
      EXPECT_LT(rel(rk.pump, d3 * pump_series_kim_karrila(1.0, xi, L)), 1e-14);
      // ... which are the notes' formulas (d^3 times a_pu for the pump)
      const ld d = 2.0L * a;
      EXPECT_LT(rel(rs.squeeze, ref_squeeze(d, d, h)), kRelTol);
      EXPECT_LT(rel(rs.shear, ref_shear(d, d, h)), kRelTol);
      EXPECT_LT(rel(rs.pump, d * d * d * ref_pump_seed(d, d, h)), kRelTol);
      EXPECT_LT(rel(rk.pump, d * d * d * ref_pump_kk(d, d, h)), kRelTol);
    }
  }
}

TEST(PairResistance, LevelNoneGivesZeros)
{
  for (PumpForm form : {PumpForm::Seed, PumpForm::KimKarrila}) {
    const Resistance r = pair_resistance(0.5, 0.7, 1e-3, Lubrication::None, form, Series::Paper);
    EXPECT_EQ(r.squeeze, 0.0);
    EXPECT_EQ(r.shear, 0.0);
    EXPECT_EQ(r.pump, 0.0);
  }
}

TEST(PairResistance, LevelSqueezeKeepsOnlySqueeze)
{
  for (double h : {1e-4, 1e-3, 2e-2}) {
    for (PumpForm form : {PumpForm::Seed, PumpForm::KimKarrila}) {
      const Resistance rsq =
          pair_resistance(0.5, 0.7, h, Lubrication::Squeeze, form, Series::Paper);
      const Resistance rf = pair_resistance(0.5, 0.7, h, Lubrication::Full, form, Series::Paper);
      EXPECT_EQ(rsq.squeeze, rf.squeeze);
      EXPECT_GT(rsq.squeeze, 0.0);
      EXPECT_EQ(rsq.shear, 0.0);
      EXPECT_EQ(rsq.pump, 0.0);
      EXPECT_GT(rf.shear, 0.0);
      EXPECT_GT(rf.pump, 0.0);
    }
  }
}

TEST(PairResistance, PumpFormSelectsSeries)
{
  // Same squeeze and shear; the pump differs, and only the KK form has the
  // eq 9.27 value.  For equal spheres, leading order: seed L/8, KK L/5 (x d^3).
  const double a = 0.5, h = 1e-6;
  const Resistance rs = pair_resistance(a, a, h, Lubrication::Full, PumpForm::Seed, Series::Paper);
  const Resistance rk =
      pair_resistance(a, a, h, Lubrication::Full, PumpForm::KimKarrila, Series::Paper);
  EXPECT_EQ(rs.squeeze, rk.squeeze);
  EXPECT_EQ(rs.shear, rk.shear);
  const double L = std::log(a / h);
  EXPECT_NEAR(rs.pump / (8 * a * a * a * L), 0.125, 1e-6);
  EXPECT_NEAR(rk.pump / (8 * a * a * a * L), 0.2, 1e-6);
}

// All three resistances must be positive (dissipative) and decrease as the gap
// opens, over the whole lubrication range for the paper's 1:1.4 mixture.
TEST(PairResistance, PositiveAndDecreasingWithGap)
{
  const double pairs[][2] = {{0.5, 0.5}, {0.5, 0.7}, {0.7, 0.7}};
  for (const auto &p : pairs) {
    for (PumpForm form : {PumpForm::Seed, PumpForm::KimKarrila}) {
      Resistance prev = pair_resistance(p[0], p[1], 1e-5, Lubrication::Full, form, Series::Paper);
      for (double h = 2e-5; h <= 0.06; h *= 1.3) {
        const Resistance r = pair_resistance(p[0], p[1], h, Lubrication::Full, form, Series::Paper);
        EXPECT_GT(r.squeeze, 0.0);
        EXPECT_GT(r.shear, 0.0);
        EXPECT_GT(r.pump, 0.0);
        EXPECT_LT(r.squeeze, prev.squeeze) << "h=" << h;
        EXPECT_LT(r.shear, prev.shear) << "h=" << h;
        EXPECT_LT(r.pump, prev.pump) << "h=" << h;
        prev = r;
      }
    }
  }
}

/* ------------------------------------------------------------------------ */
/* series jeffrey/onishi                                                      */

// Squeeze and shear are Jeffrey & Onishi's near-contact forms, the same
// from either sphere's side with no averaging; the pump keeps its form.
TEST(SeriesJeffreyOnishi, SqueezeAndShearAreTheSameFromEitherSide)
{
  for (double dj : {1.4, 0.6, 3.0, 1.0}) {
    const double di = 1.0, ai = di / 2, aj = dj / 2;
    for (double g : kGapOverA) {
      const double h = g * ai;
      const Resistance jo =
          pair_resistance(ai, aj, h, Lubrication::Full, PumpForm::Seed, Series::JeffreyOnishi);
      const Resistance paper =
          pair_resistance(ai, aj, h, Lubrication::Full, PumpForm::Seed, Series::Paper);
      EXPECT_LT(rel(jo.squeeze, ref_squeeze_jo(di, dj, h)), kRelTol) << "dj=" << dj << " h/a=" << g;
      EXPECT_LT(rel(jo.squeeze, ref_squeeze_jo(dj, di, h)), kRelTol) << "dj=" << dj << " h/a=" << g;
      EXPECT_LT(rel(jo.shear, ref_shear_jo(di, dj, h)), kRelTol) << "dj=" << dj << " h/a=" << g;
      EXPECT_LT(rel(jo.shear, ref_shear_jo(dj, di, h)), kRelTol) << "dj=" << dj << " h/a=" << g;
      EXPECT_EQ(jo.pump, paper.pump);
      if (dj == di) {    // equal spheres: the two series are one
        EXPECT_LT(rel(jo.squeeze, paper.squeeze), 1e-14);
        EXPECT_LT(rel(jo.shear, paper.shear), 1e-14);
      }
    }
  }
}

// For the paper's 1:1.4 mixture the factor beta changes the O(ln) squeeze
// term of unequal pairs by several per cent of the squeeze resistance's
// logarithmic part; the paper's form exceeds Jeffrey & Onishi's there.
TEST(SeriesJeffreyOnishi, DiffersFromThePapersForUnequalSpheres)
{
  const double ai = 0.5, aj = 0.7, h = 1e-3;
  const Resistance jo =
      pair_resistance(ai, aj, h, Lubrication::Squeeze, PumpForm::Seed, Series::JeffreyOnishi);
  const Resistance paper =
      pair_resistance(ai, aj, h, Lubrication::Squeeze, PumpForm::Seed, Series::Paper);
  const double lead = ai * ai * aj * aj / ((ai + aj) * (ai + aj) * h);
  const double change = (paper.squeeze - jo.squeeze) / (paper.squeeze - lead);
  EXPECT_GT(change, 0.01);
  EXPECT_LT(change, 0.2);
}

/* ------------------------------------------------------------------------ */
/* the pair loop's own logarithm                                              */

// log_positive against std::log over the whole range of normal doubles, and
// densely over the gaps the resistances see (h_min .. h_max, in any units)
TEST(LogPositive, AgreesWithStdLog)
{
  std::vector<double> xs;
  for (double x = 1e-300; x < 1e300; x *= 1.37) xs.push_back(x);
  for (double x = 1e-8; x < 10.0; x *= 1.0001) xs.push_back(x);
  for (double x : {1.0, 2.0, 0.5, std::sqrt(2.0), std::sqrt(0.5), 0.7071067811865476,
                   1.4142135623730951, 4.9406564584124654e-300})
    xs.push_back(x);
  double worst = 0.0;
  for (double x : xs) {
    const double want = std::log(x);
    const double err = std::fabs(log_positive(x) - want) / std::max(1.0, std::fabs(want));
    worst = std::max(worst, err);
  }
  EXPECT_LT(worst, 4e-16);
  EXPECT_EQ(log_positive(1.0), 0.0);
}
