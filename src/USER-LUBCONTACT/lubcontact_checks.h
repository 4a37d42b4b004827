/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: the checks of the styles' numeric arguments, shared
   by the pair style (command line and parameter files) and the computes.

   A number is read without exceptions (LAMMPS built without
   LAMMPS_EXCEPTIONS would end the process on one) and must be finite and
   in its range; the messages name the command, the argument, the rule and
   the value, as "<where>: <name> must be <rule>, got <value>".
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_CHECKS_H
#define LUBCONTACT_CHECKS_H

#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstdlib>
#include <string>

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
  // e.g. "> 0", ">= 0", "in (0, 1]", "an integer in [1, 10]"; empty for any number
  std::string rule() const
  {
    std::string bounds;
    if (std::isfinite(lo) && std::isfinite(hi))
      bounds = fmt::format("in {}{}, {}{}", lo_closed ? "[" : "(", lo, hi, hi_closed ? "]" : ")");
    else if (std::isfinite(lo))
      bounds = fmt::format("{} {}", lo_closed ? ">=" : ">", lo);
    else if (std::isfinite(hi))
      bounds = fmt::format("{} {}", hi_closed ? "<=" : "<", hi);
    if (!integer) return bounds;
    return bounds.empty() ? "an integer" : "an integer " + bounds;
  }
};

inline Range any_number() { return {-INFINITY, INFINITY, false, false, false}; }
inline Range at_least(double lo) { return {lo, INFINITY, true, false, false}; }
inline Range above(double lo) { return {lo, INFINITY, false, false, false}; }
inline Range above_up_to(double lo, double hi) { return {lo, hi, false, true, false}; }
inline Range integer_in(double lo, double hi) { return {lo, hi, true, true, true}; }

// Whether word is a whole decimal number (no nan, inf or trailing text), and its value;
// one beyond the range of a double reads as +-inf, which the range check refuses.
inline bool parse_number(const std::string &word, double &value)
{
  if (!LAMMPS_NS::utils::is_double(word)) return false;    // letters other than e, E
  char *end = nullptr;
  value = std::strtod(word.c_str(), &end);
  return end == word.c_str() + word.size();
}

inline std::string not_a_number(const std::string &name, const std::string &word)
{
  return fmt::format("{} must be a number, got '{}'", name, word);
}

// What is wrong with value for the rule, or "" when nothing is.
inline std::string range_problem(const std::string &name, double value, const Range &range,
                                 const std::string &why = "")
{
  const bool finite = std::isfinite(value);
  if (finite && range.contains(value)) return "";
  std::string rule = range.rule();
  if (!finite) rule = rule.empty() ? "finite" : "finite and " + rule;
  if (!why.empty()) rule += " (" + why + ")";
  return fmt::format("{} must be {}, got {}{}", name, rule, value,
                     finite ? "" : " (a number beyond the range of a double)");
}

// Stop every rank unless value is finite and in range (where: the command).
inline void check_range(LAMMPS_NS::Error *error, const char *file, int line,
                        const std::string &where, const std::string &name, double value,
                        const Range &range, const std::string &why = "")
{
  const std::string problem = range_problem(name, value, range, why);
  if (!problem.empty()) error->all(file, line, where + ": " + problem);
}

// An argument read from the command line: a number, finite and in range.
inline double numeric_argument(LAMMPS_NS::Error *error, const char *file, int line,
                               const std::string &where, const std::string &name,
                               const std::string &word, const Range &range,
                               const std::string &why = "")
{
  double value;
  if (!parse_number(word, value)) error->all(file, line, where + ": " + not_a_number(name, word));
  check_range(error, file, line, where, name, value, range, why);
  return value;
}

// A yes/no argument read from the command line: true for yes.
inline bool yes_no_argument(LAMMPS_NS::Error *error, const char *file, int line,
                            const std::string &where, const std::string &name,
                            const std::string &word)
{
  if (word != "yes" && word != "no")
    error->all(file, line, where + ": " + name + " must be yes or no, not " + word);
  return word == "yes";
}

}    // namespace LubContact

#endif
