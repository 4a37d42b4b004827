/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: fix lubcontact/drag

   Stokes drag of each sphere against the affine flow imposed by the
   deforming box (fix deform ... remap v): F = -6 pi eta a (v - u(x)),
   T = -8 pi eta a^3 (w - Omega).  Under fix_modify virial yes it tallies
   the drag's virial, the moment of the forces about the box centre at each
   atom's image in the box.  The physics is lubcontact_drag.h; this class
   reads the box, the atoms and the settings.  See
   docs/fix_lubcontact_drag.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lubcontact/drag,FixLubContactDrag);
// clang-format on
#else

#ifndef LMP_FIX_LUBCONTACT_DRAG_H
#define LMP_FIX_LUBCONTACT_DRAG_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixLubContactDrag : public Fix {
 public:
  FixLubContactDrag(class LAMMPS *, int, char **);
  ~FixLubContactDrag() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void post_force_respa(int, int, int) override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  enum class Origin { Lower, Center };

 private:
  double eta_given;         // the eta keyword's value; < 0: the pair style's
  double eta;               // the fluid viscosity in use
  double scale;             // multiplies force and torque
  std::string scale_var;    // equal-style variable giving the scale, if any
  int scale_ivar;
  bool rotation;
  Origin origin;
  int nlevels_respa;
  double unit_critical_dt;    // smallest stable timestep of the group's drag, times eta * scale
  double eta_scaled;          // eta * scale of the last step
  double power_total;         // the scalar ...
  bigint power_step;          // ... of this step (-1: not summed since the last step)
  int nmax;
  double **drag;        // per atom: force and torque of the drag
  double **pair_eta;    // pair lubcontact's eta, when the viscosity is its

  double current_scale();
  void resolve_eta();
  void check_stability(double eta_scaled);
};

}    // namespace LAMMPS_NS

#endif
#endif
