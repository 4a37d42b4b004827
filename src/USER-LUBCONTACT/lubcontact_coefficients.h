/* -*- c++ -*- ----------------------------------------------------------
   LubContact: the per-type-pair coefficients of pair_style lubcontact, as
   one table (no LAMMPS here).

   Everything about a coefficient but its use in pair_forces() is its row:
   the name (pair_coeff, parameter files, extract(), fix adapt), what it is
   and its units, the values it may take and why, how unset type pairs mix
   it, and whether extract() hands it out, so that fix adapt may change it
   during a run.  The row order is the order of pair_coeff, of parameter
   files and of restart files.  The pair style reads, checks, mixes,
   writes, extracts and words its messages by walking the table.  A new
   coefficient is a member of PairCoefficients (lubcontact_kernels.h),
   used there by the kernel, and one row here; the static_asserts below
   fail to compile until both are there.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_COEFFICIENTS_H
#define LUBCONTACT_COEFFICIENTS_H

#include "lubcontact_kernels.h"
#include "lubcontact_range.h"

#include <cmath>
#include <string>

namespace LubContact {

// How a type pair I J that pair_coeff did not set gets a coefficient from I I and J J.
enum class Mixing { Arithmetic, Geometric };

struct CoefficientSpec {
  const char *name;
  double PairCoefficients::*member;    // where pair_forces() reads it
  const char *meaning;                 // what it is, with its units
  Range range;                         // the values it may take ...
  const char *why;                     // ... and why, where that is not plain ("" then)
  Mixing mixing;
  // extract() hands it out (so fix adapt may change it during a run); h_max
  // not, as it sets the neighbour cut-off at run set-up
  bool adaptable;
};

constexpr int NCOEFF = sizeof(PairCoefficients) / sizeof(double);

constexpr CoefficientSpec COEFFICIENTS[] = {
    {"eta", &PairCoefficients::eta, "fluid viscosity (viscosity units)", at_least(0.0), "",
     Mixing::Arithmetic, true},
    {"h_min", &PairCoefficients::hmin,
     "regularisation gap (distance units, or a multiple of the pair's diameter)", above(0.0),
     "it regularises 1/h", Mixing::Arithmetic, true},
    {"h_max", &PairCoefficients::hmax, "interaction cut-off gap (as h_min)", above(0.0), "",
     Mixing::Arithmetic, false},
    {"k_n", &PairCoefficients::kn, "normal contact stiffness (force/distance units)", above(0.0),
     "", Mixing::Geometric, true},
    {"k_t", &PairCoefficients::kt, "tangential contact stiffness (force/distance units)",
     at_least(0.0), "", Mixing::Geometric, true},
    {"mu_p", &PairCoefficients::mu, "Coulomb friction coefficient (unitless)", at_least(0.0), "",
     Mixing::Arithmetic, true},
    {"k_rep", &PairCoefficients::krep, "repulsion strength (force x distance^5/4 units)",
     at_least(0.0), "", Mixing::Geometric, true},
};

static_assert(sizeof(PairCoefficients) == NCOEFF * sizeof(double),
              "PairCoefficients holds doubles only, one per row of COEFFICIENTS");
static_assert(sizeof(COEFFICIENTS) / sizeof(COEFFICIENTS[0]) == NCOEFF,
              "one row of COEFFICIENTS per member of PairCoefficients");

// The row of a member of PairCoefficients (NCOEFF for none).
constexpr int coefficient_index(double PairCoefficients::*member, int k = 0)
{
  return (k == NCOEFF || COEFFICIENTS[k].member == member) ? k : coefficient_index(member, k + 1);
}

inline const char *coefficient_name(double PairCoefficients::*member)
{
  return COEFFICIENTS[coefficient_index(member)].name;
}

// The names from row first on, e.g. "eta h_min h_max k_n k_t mu_p k_rep".
inline std::string coefficient_names(int first = 0)
{
  std::string names;
  for (int k = first; k < NCOEFF; k++)
    names += (k > first ? " " : "") + std::string(COEFFICIENTS[k].name);
  return names;
}

// values[] in table order <-> PairCoefficients
inline PairCoefficients coefficients_of(const double *values)
{
  PairCoefficients c;
  for (int k = 0; k < NCOEFF; k++) c.*COEFFICIENTS[k].member = values[k];
  return c;
}

inline void values_of(const PairCoefficients &c, double *values)
{
  for (int k = 0; k < NCOEFF; k++) values[k] = c.*COEFFICIENTS[k].member;
}

// Row k of a type pair I J mixed from I I's value a and J J's value b.
inline double mix_coefficient(int k, double a, double b)
{
  return COEFFICIENTS[k].mixing == Mixing::Geometric ? std::sqrt(a * b) : 0.5 * (a + b);
}

// Each coefficient finite and in its range, and h_min < h_max.
inline bool coefficients_valid(const PairCoefficients &c)
{
  for (int k = 0; k < NCOEFF; k++) {
    const double value = c.*COEFFICIENTS[k].member;
    if (!std::isfinite(value) || !COEFFICIENTS[k].range.contains(value)) return false;
  }
  return c.hmin < c.hmax;
}

}    // namespace LubContact

#endif
