// Unit tests of the coefficient table in lubcontact_coefficients.h: each
// row names one member of PairCoefficients, in the documented order, with
// the documented ranges, mixing and adaptability (docs/pair_lubcontact.rst).

#include "lubcontact_coefficients.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

using namespace LubContact;

namespace {

// the paper's base case, in table order
const double BASE[NCOEFF] = {0.1, 0.001, 0.05, 20000.0, 5714.285714, 0.2, 0.0};

}    // namespace

TEST(CoefficientTable, TheOrderOfPairCoeff)
{
  EXPECT_EQ(coefficient_names(), "eta h_min h_max k_n k_t mu_p k_rep");
  EXPECT_EQ(coefficient_names(5), "mu_p k_rep");
  EXPECT_EQ(coefficient_names(NCOEFF), "");
  EXPECT_EQ(coefficient_index(&PairCoefficients::eta), 0);
  EXPECT_EQ(coefficient_index(&PairCoefficients::hmax), 2);
  EXPECT_EQ(coefficient_index(&PairCoefficients::krep), NCOEFF - 1);
  EXPECT_STREQ(coefficient_name(&PairCoefficients::mu), "mu_p");
}

TEST(CoefficientTable, EveryMemberHasOneRow)
{
  std::set<std::string> names;
  for (int k = 0; k < NCOEFF; k++) names.insert(COEFFICIENTS[k].name);
  EXPECT_EQ(static_cast<int>(names.size()), NCOEFF);
  // distinct values in, each member set once and read back in the same row
  double values[NCOEFF], back[NCOEFF];
  for (int k = 0; k < NCOEFF; k++) values[k] = k + 1.0;
  const PairCoefficients c = coefficients_of(values);
  const double members[] = {c.eta, c.hmin, c.hmax, c.kn, c.kt, c.mu, c.krep};
  std::set<double> seen(members, members + NCOEFF);
  EXPECT_EQ(static_cast<int>(seen.size()), NCOEFF);
  EXPECT_EQ(c.eta, 1.0);
  EXPECT_EQ(c.hmin, 2.0);
  EXPECT_EQ(c.krep, 7.0);
  values_of(c, back);
  for (int k = 0; k < NCOEFF; k++) EXPECT_EQ(back[k], values[k]) << COEFFICIENTS[k].name;
}

TEST(CoefficientTable, MixingIsArithmeticForLengthsViscosityAndFriction)
{
  for (int k = 0; k < NCOEFF; k++) {
    const std::string name = COEFFICIENTS[k].name;
    const bool geometric = (name == "k_n" || name == "k_t" || name == "k_rep");
    EXPECT_DOUBLE_EQ(mix_coefficient(k, 2.0, 8.0), geometric ? 4.0 : 5.0) << name;
    EXPECT_EQ(mix_coefficient(k, 3.0, 3.0), 3.0) << name;
  }
}

TEST(CoefficientTable, AllButHmaxAreAdaptable)
{
  for (int k = 0; k < NCOEFF; k++)
    EXPECT_EQ(COEFFICIENTS[k].adaptable, std::string(COEFFICIENTS[k].name) != "h_max")
        << COEFFICIENTS[k].name;
}

TEST(CoefficientTable, TheRanges)
{
  EXPECT_TRUE(coefficients_valid(coefficients_of(BASE)));
  // the documented rules: h_min, h_max and k_n > 0, the others >= 0
  for (int k = 0; k < NCOEFF; k++) {
    const std::string name = COEFFICIENTS[k].name;
    const bool positive = (name == "h_min" || name == "h_max" || name == "k_n");
    double values[NCOEFF];
    for (int m = 0; m < NCOEFF; m++) values[m] = BASE[m];
    values[k] = 0.0;
    EXPECT_EQ(coefficients_valid(coefficients_of(values)), !positive) << name << " 0";
    values[k] = -1e-6;
    EXPECT_FALSE(coefficients_valid(coefficients_of(values))) << name << " negative";
    values[k] = NAN;
    EXPECT_FALSE(coefficients_valid(coefficients_of(values))) << name << " nan";
    values[k] = INFINITY;
    EXPECT_FALSE(coefficients_valid(coefficients_of(values))) << name << " inf";
    EXPECT_EQ(COEFFICIENTS[k].range.contains(0.0), !positive) << name;
    EXPECT_TRUE(COEFFICIENTS[k].range.contains(1.0)) << name;
  }
}

TEST(CoefficientTable, HminMustBeSmallerThanHmax)
{
  PairCoefficients c = coefficients_of(BASE);
  c.hmin = c.hmax;
  EXPECT_FALSE(coefficients_valid(c));
  c.hmin = 2.0 * c.hmax;
  EXPECT_FALSE(coefficients_valid(c));
  c.hmin = 0.5 * c.hmax;
  EXPECT_TRUE(coefficients_valid(c));
}
