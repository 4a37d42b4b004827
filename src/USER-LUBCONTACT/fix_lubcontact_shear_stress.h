/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: fix lubcontact/shear_stress

   Stress-controlled shear: each step it reads the shear stress the pair
   style tallied (its global virial, which the fix has LAMMPS compute on
   every step) and chooses the shear rate of the next step, which fix deform
   applies through two equal-style variables referring to this fix's
   outputs (fix deform ... xy variable v_tilt v_rate remap v).  See
   docs/fix_lubcontact_shear_stress.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lubcontact/shear_stress,FixLubContactShearStress);
// clang-format on
#else

#ifndef LMP_FIX_LUBCONTACT_SHEAR_STRESS_H
#define LMP_FIX_LUBCONTACT_SHEAR_STRESS_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixLubContactShearStress : public Fix {
 public:
  FixLubContactShearStress(class LAMMPS *, int, char **);
  ~FixLubContactShearStress() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override {}
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  // the sheared tilt: index in domain->h (5 xy, 4 xz, 3 yz), the velocity
  // component that varies (0 x, 1 y) and the gradient direction (1 y, 2 z)
  int tilt_index, flow_dim, gradient_dim;
  std::string component;
  double target_value;       // the target when it is a constant
  std::string target_var;    // equal-style variable giving the target, if any
  int target_ivar;
  double tau;              // controller time constant
  double rate;             // the shear rate in effect since the last step
  double eta_estimate;     // apparent viscosity sigma/rate of the last usable step; <= 0: none
  double eta_min;          // floor of the apparent viscosity; < 0: pair lubcontact's eta
  double eta_floor;        // the floor in use
  double rate_max;         // |rate| above this stops the run; < 0: 0.01 / dt
  bool affine;             // shift the velocities by each change of the affine profile
  double strain;           // integral of rate dt since the fix was defined
  double tilt_run;         // tilt change since the present run began
  double tilt_begin;       // the tilt at the set-up of the present run
  double hrate_given;      // the tilt rate given to fix deform at the last step
  bool check_box;          // whether the box's tilt can be checked this step
  double sigma;            // the shear stress measured at the last step
  double target_now;       // the target at the last step
  std::string press_id;    // internal compute pressure: makes the virial tallied each step
  class Compute *press;

  double measure_stress();
  double current_target();
  double gradient_length() const;
  double effective_rate_max() const;
  void update_rate();
};

}    // namespace LAMMPS_NS

#endif
#endif
