/* -*- c++ -*- ----------------------------------------------------------
   LubContact: the values a numeric argument of the styles may take, as
   plain data (no LAMMPS here; lubcontact_checks.h words the rules and
   stops on a value outside them).
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_RANGE_H
#define LUBCONTACT_RANGE_H

#include <cmath>

namespace LubContact {

// The values an argument may take besides being finite: lo .. hi, each end
// open or closed (an infinite end is no bound), integers only if asked.
struct Range {
  double lo, hi;
  bool lo_closed, hi_closed, integer;

  bool contains(double v) const
  {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi) &&
        (!integer || v == std::floor(v));
  }
};

constexpr Range any_number()
{
  return {-INFINITY, INFINITY, false, false, false};
}
constexpr Range at_least(double lo)
{
  return {lo, INFINITY, true, false, false};
}
constexpr Range above(double lo)
{
  return {lo, INFINITY, false, false, false};
}
constexpr Range above_up_to(double lo, double hi)
{
  return {lo, hi, false, true, false};
}
constexpr Range integer_in(double lo, double hi)
{
  return {lo, hi, true, true, true};
}

}    // namespace LubContact

#endif
