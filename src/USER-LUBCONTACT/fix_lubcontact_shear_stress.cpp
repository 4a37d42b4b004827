/* ----------------------------------------------------------------------
   LubContact package: fix lubcontact/shear_stress

   The rate law (docs/fix_lubcontact_shear_stress.rst says why):
     eta_n    = sigma_n / rate_n            when that is a number >= eta_min
                (the last such value otherwise, or the eta keyword's)
     rate_n+1 = rate_n + (dt / tau) (target_n - sigma_n) / eta_n
   With dt = tau it is the exact solution, at the present configuration, of
   sigma(rate) = target for a stress proportional to the rate (the Stokes
   limit); tau > dt relaxes it for the parts of the stress (contacts, the
   spheres' inertia) that follow a change of rate with a delay.
------------------------------------------------------------------------- */

#include "fix_lubcontact_shear_stress.h"

#include "lubcontact_checks.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "input.h"
#include "modify.h"
#include "pair.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using LubContact::above;
using LubContact::any_number;
using LubContact::check_range;
using LubContact::numeric_argument;
using LubContact::yes_no_argument;

namespace {
const char *const WHERE = "fix lubcontact/shear_stress";
// the default rate_max: a strain of 1 % per step, far beyond any rate the
// package's resolution of a gap (h_min) allows
constexpr double DEFAULT_STRAIN_PER_STEP = 0.01;
// the smallest tau, in timesteps, that held the stress both in steady shear
// and after a reversal in the measurements of the doc page
constexpr double MEASURED_STABLE_STEPS = 10.0;
// virial component of each tilt index (domain->h: 3 yz, 4 xz, 5 xy)
int virial_index(int tilt_index)
{
  return tilt_index == 5 ? 3 : (tilt_index == 4 ? 4 : 5);
}
enum Output { RATE = 0, STRAIN, TILT_RUN, TILT_RATE, STRESS, TARGET, ETA, NOUTPUT };
}    // namespace

FixLubContactShearStress::FixLubContactShearStress(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), tilt_index(5), flow_dim(0), gradient_dim(1), component("xy"),
    target_value(0.0), target_ivar(-1), tau(-1.0), rate(0.0), eta_estimate(-1.0), eta_min(-1.0),
    eta_floor(0.0), rate_max(-1.0), affine(true), strain(0.0), tilt_run(0.0), tilt_begin(0.0),
    hrate_given(0.0), check_box(false), sigma(0.0), target_now(0.0), press(nullptr)
{
  if (narg < 4)
    error->all(FLERR,
               "{}: expected 'fix ID group lubcontact/shear_stress target keyword value ...' "
               "(target: a number or v_name)",
               WHERE);
  const std::string target = arg[3];
  if (target.compare(0, 2, "v_") == 0)
    target_var = target.substr(2);
  else
    target_value =
        numeric_argument(error, FLERR, WHERE, "target", target, any_number(), "or v_name");

  int iarg = 4;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg) error->all(FLERR, "{}: keyword {} needs a value", WHERE, key);
    const std::string value = arg[iarg + 1];
    if (key == "component") {
      if (value == "xy") {
        tilt_index = 5, flow_dim = 0, gradient_dim = 1;
      } else if (value == "xz") {
        tilt_index = 4, flow_dim = 0, gradient_dim = 2;
      } else if (value == "yz") {
        tilt_index = 3, flow_dim = 1, gradient_dim = 2;
      } else {
        error->all(FLERR, "{}: component must be a shear (tilt) component, xy, xz or yz, not {}",
                   WHERE, value);
      }
      component = value;
    } else if (key == "tau") {
      tau = numeric_argument(error, FLERR, WHERE, "tau", value, above(0.0), "a time");
    } else if (key == "rate0") {
      rate = numeric_argument(error, FLERR, WHERE, "rate0", value, any_number());
    } else if (key == "eta") {
      eta_estimate = numeric_argument(error, FLERR, WHERE, "eta", value, above(0.0));
    } else if (key == "eta_min") {
      eta_min = numeric_argument(error, FLERR, WHERE, "eta_min", value, above(0.0));
    } else if (key == "rate_max") {
      rate_max = numeric_argument(error, FLERR, WHERE, "rate_max", value, above(0.0));
    } else if (key == "affine") {
      affine = yes_no_argument(error, FLERR, WHERE, "affine", value);
    } else {
      error->all(FLERR,
                 "{}: unknown keyword {} (expected component, tau, rate0, eta, eta_min, "
                 "rate_max or affine)",
                 WHERE, key);
    }
    iarg += 2;
  }
  if (tau < 0.0)
    error->all(FLERR, "{}: keyword tau (the controller's time constant) is required", WHERE);
  if (rate == 0.0 && eta_estimate < 0.0)
    error->all(FLERR,
               "{}: with rate0 0 (the default) the first step has no viscosity to go by: give "
               "rate0 (a non-zero starting rate) or eta (the expected sigma/rate)",
               WHERE);
  if (rate_max > 0.0 && std::fabs(rate) > rate_max)
    error->all(FLERR, "{}: rate0 {} exceeds rate_max {}", WHERE, rate, rate_max);

  press_id = std::string(id) + "_shear_stress_virial";
  modify->add_compute(press_id + " all pressure NULL virial");

  vector_flag = 1;
  size_vector = NOUTPUT;
  extvector = 0;
  global_freq = 1;
  restart_global = 1;
  dynamic_group_allow = 0;
}

FixLubContactShearStress::~FixLubContactShearStress()
{
  if (modify->find_compute(press_id) >= 0) modify->delete_compute(press_id);
}

int FixLubContactShearStress::setmask()
{
  return PRE_EXCHANGE | POST_FORCE;
}

double FixLubContactShearStress::effective_rate_max() const
{
  return rate_max > 0.0 ? rate_max : DEFAULT_STRAIN_PER_STEP / update->dt;
}

void FixLubContactShearStress::init()
{
  if (!target_var.empty()) {
    target_ivar = input->variable->find(target_var.c_str());
    if (target_ivar < 0)
      error->all(FLERR, "{}: variable {} (the target) does not exist", WHERE, target_var);
    if (!input->variable->equalstyle(target_ivar))
      error->all(FLERR, "{}: variable {} (the target) must be equal-style", WHERE, target_var);
  }
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "{}: works with run_style verlet only, not {}", WHERE,
               update->integrate_style);
  if (!domain->triclinic)
    error->all(FLERR,
               "{}: the box must be triclinic (region prism, or change_box all triclinic): "
               "the shear is a change of its {} tilt",
               WHERE, component);
  // (find_fix_by_style of 29Sep2021 is get_fix_by_style in 4Feb2025: a loop serves both)
  bool deform = false;
  for (int i = 0; i < modify->nfix; i++)
    if (utils::strmatch(modify->fix[i]->style, "^deform")) deform = true;
  if (!deform)
    error->all(FLERR,
               "{}: no fix deform: the rate is applied by 'fix deform 1 {} variable v_tilt "
               "v_hrate remap v' with 'variable tilt equal f_{}[3]' and 'variable hrate equal "
               "f_{}[4]'",
               WHERE, component, id, id);
  if (!domain->deform_vremap)
    error->all(FLERR,
               "{}: fix deform must use 'remap v' (not remap x or none): the shear reaches "
               "the spheres through the ghost atoms' velocities across the sheared boundary",
               WHERE);
  if (!force->pair) error->all(FLERR, "{}: there is no pair style, so no stress to control", WHERE);
  // the rate law in the Stokes limit: e_{n+1} = (1 - dt/tau) e_n, which
  // alternates in sign for dt > tau and diverges for dt >= 2 tau
  if (update->dt > tau)
    error->all(FLERR,
               "{}: tau {} is below the timestep {}: each correction would overshoot (and "
               "diverge for tau <= dt/2); raise tau to at least the timestep (10 or more "
               "timesteps held the stress, docs/fix_lubcontact_shear_stress.rst)",
               WHERE, tau, update->dt);
  // measured (bench/stress_control.py, docs page): a dense suspension answers
  // an affine change of rate 4 to 5 times more strongly than sigma/rate says,
  // so the loop's gain is that much larger than dt/tau
  if (update->dt * MEASURED_STABLE_STEPS > tau * (1.0 + 1e-12) && comm->me == 0)
    error->warning(FLERR,
                   "{}: tau {} is under {} timesteps ({}): in a dense suspension (N 400, phi "
                   "0.54) tau of 1 to 3 timesteps did not hold the stress in steady shear (the "
                   "rate alternated from step to step without end), and 5 held it there but "
                   "not after a reversal; raise tau to at least {}",
                   WHERE, tau, MEASURED_STABLE_STEPS, update->dt,
                   MEASURED_STABLE_STEPS * update->dt);
  if (std::fabs(rate) > effective_rate_max())
    error->all(FLERR, "{}: the rate {} exceeds rate_max {}", WHERE, rate, effective_rate_max());

  eta_floor = eta_min;
  if (eta_floor <= 0.0) {
    Pair *lub = force->pair_match("lubcontact", 1);
    int dim = 0;
    auto pair_eta = lub ? (double **) lub->extract("eta", dim) : nullptr;
    if (!pair_eta)
      error->all(FLERR,
                 "{}: without eta_min the floor of the apparent viscosity is pair "
                 "lubcontact's eta, and there is no pair lubcontact: give 'eta_min VALUE'",
                 WHERE);
    eta_floor = pair_eta[1][1];
  }

  const int icompute = modify->find_compute(press_id);
  if (icompute < 0) error->all(FLERR, "{}: its compute {} was deleted", WHERE, press_id);
  press = modify->compute[icompute];
}

double FixLubContactShearStress::gradient_length() const
{
  return domain->h[gradient_dim];
}

// The box's rate for the first step of a run: fix deform's variable style
// sets it only at the end of a step (its init sets it to 0), and the ghost
// atoms' velocities take it before the first force evaluation.
void FixLubContactShearStress::setup_pre_exchange()
{
  hrate_given = rate * gradient_length();
  domain->h_rate[tilt_index] = hrate_given;
  tilt_begin = domain->h[tilt_index];
  tilt_run = 0.0;
}

void FixLubContactShearStress::setup(int /*vflag*/)
{
  check_box = true;
  sigma = measure_stress();
  target_now = current_target();
  if (rate != 0.0 && sigma / rate >= eta_floor) eta_estimate = sigma / rate;
  press->addstep(update->ntimestep + 1);
}

double FixLubContactShearStress::current_target()
{
  if (target_ivar < 0) return target_value;
  const double value = input->variable->compute_equal(target_ivar);
  check_range(error, FLERR, WHERE, "target (variable " + target_var + ")", value, any_number());
  return value;
}

// The shear stress of the pair style on this step: -W/V of the tallied virial.
double FixLubContactShearStress::measure_stress()
{
  Pair *pair = force->pair;
  // the integrator records the step of the last force pass that tallied the
  // global virial (as compute pressure checks it)
  if (update->vflag_global != update->ntimestep)
    error->all(FLERR,
               "{}: the pair style tallied no virial on step {} (the fix's compute {} asks "
               "for it on every step)",
               WHERE, update->ntimestep, press_id);
  const double local = pair->virial[virial_index(tilt_index)];
  double total = 0.0;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  const double volume = domain->xprd * domain->yprd * domain->zprd;
  return -total / volume;
}

void FixLubContactShearStress::post_force(int /*vflag*/)
{
  // fix deform must have applied the rate and tilt this fix gave it
  const double length = gradient_length();
  if (check_box) {
    const double flip_length = (tilt_index == 3) ? domain->yprd : domain->xprd;
    double off = domain->h[tilt_index] - (tilt_begin + tilt_run);
    off -= flip_length * std::round(off / flip_length);
    const double tol = 1e-9 * (std::fabs(flip_length) + std::fabs(tilt_run));
    if (domain->h_rate[tilt_index] != hrate_given || std::fabs(off) > tol)
      error->all(FLERR,
                 "{}: fix deform does not take its {} tilt from this fix (at step {} the tilt "
                 "is {} where {} was expected, its rate {} where {} was given): use 'fix deform "
                 "1 {} variable v_tilt v_hrate remap v' with 'variable tilt equal f_{}[3]' and "
                 "'variable hrate equal f_{}[4]', and no 'run ... start/stop'",
                 WHERE, component, update->ntimestep, domain->h[tilt_index], tilt_begin + tilt_run,
                 domain->h_rate[tilt_index], hrate_given, component, id, id);
  }

  // the step just made had the rate given at the last one
  strain += rate * update->dt;
  tilt_run += rate * length * update->dt;

  sigma = measure_stress();
  target_now = current_target();
  press->addstep(update->ntimestep + 1);
  update_rate();
}

void FixLubContactShearStress::update_rate()
{
  if (rate != 0.0 && std::isfinite(sigma / rate) && sigma / rate >= eta_floor)
    eta_estimate = sigma / rate;
  if (eta_estimate <= 0.0)
    error->all(FLERR,
               "{}: at step {} the stress {} and rate {} give no viscosity to go by (the rate "
               "is zero or the stress is of the other sign) and none is known yet: give eta "
               "(the expected sigma/rate)",
               WHERE, update->ntimestep, sigma, rate);
  const double new_rate =
      rate + (update->dt / tau) * (target_now - sigma) / std::fmax(eta_estimate, eta_floor);
  const double limit = effective_rate_max();
  if (!std::isfinite(new_rate) || std::fabs(new_rate) > limit)
    error->all(FLERR,
               "{}: the controller is unstable at step {}: the rate would be {} (rate_max {}), "
               "the stress is {} against the target {}: raise tau (now {}, {} timesteps), lower "
               "the target or raise rate_max",
               WHERE, update->ntimestep, new_rate, limit, sigma, target_now, tau, tau / update->dt);

  if (affine && new_rate != rate) {
    // the fluid follows the change of rate at once: the affine profile about
    // the box's mid-plane changes with it
    const double change = new_rate - rate;
    const double mid = 0.5 * (domain->boxlo[gradient_dim] + domain->boxhi[gradient_dim]);
    double **x = atom->x, **v = atom->v;
    const int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & groupbit) v[i][flow_dim] += change * (x[i][gradient_dim] - mid);
  }
  rate = new_rate;
  hrate_given = rate * gradient_length();
}

double FixLubContactShearStress::compute_vector(int n)
{
  switch (n) {
    case RATE:
      return rate;
    case STRAIN:
      return strain;
    case TILT_RUN:
      return tilt_run;
    case TILT_RATE:
      return rate * gradient_length();
    case STRESS:
      return sigma;
    case TARGET:
      return target_now;
    case ETA:
      return eta_estimate > 0.0 ? eta_estimate : 0.0;
  }
  return 0.0;
}

/* The state: the present rate, the strain and the viscosity estimate, so
   that a continued run goes on at the rate it had. */

namespace {
enum RestartEntry { R_RATE = 0, R_STRAIN, R_ETA, NRESTART };
}

void FixLubContactShearStress::write_restart(FILE *fp)
{
  const double list[NRESTART] = {rate, strain, eta_estimate};
  if (comm->me == 0) {
    const int size = NRESTART * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), NRESTART, fp);
  }
}

void FixLubContactShearStress::restart(char *buf)
{
  const double *list = (const double *) buf;
  rate = list[R_RATE];
  strain = list[R_STRAIN];
  eta_estimate = list[R_ETA];
}
