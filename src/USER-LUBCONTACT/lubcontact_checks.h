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

#include "lubcontact_range.h"

#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace LubContact {

// The rule of a range in words, e.g. "> 0", ">= 0", "in (0, 1]", "an integer
// in [1, 10]"; empty for any number.
inline std::string range_rule(const Range &range)
{
  std::string bounds;
  const double lo = range.lo, hi = range.hi;
  if (std::isfinite(lo) && std::isfinite(hi))
    bounds = fmt::format("in {}{}, {}{}", range.lo_closed ? "[" : "(", lo, hi,
                         range.hi_closed ? "]" : ")");
  else if (std::isfinite(lo))
    bounds = fmt::format("{} {}", range.lo_closed ? ">=" : ">", lo);
  else if (std::isfinite(hi))
    bounds = fmt::format("{} {}", range.hi_closed ? "<=" : "<", hi);
  if (!range.integer) return bounds;
  return bounds.empty() ? "an integer" : "an integer " + bounds;
}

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
  std::string rule = range_rule(range);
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
