/* ----------------------------------------------------------------------
   LubContact package: fix lubcontact/drag
------------------------------------------------------------------------- */

#include "fix_lubcontact_drag.h"

#include "lubcontact_checks.h"
#include "lubcontact_drag.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "memory.h"
#include "pair.h"
#include "respa.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using LubContact::above;
using LubContact::at_least;
using LubContact::check_range;
using LubContact::numeric_argument;
using LubContact::yes_no_argument;

namespace {
const char *const WHERE = "fix lubcontact/drag";
// moment of inertia of a solid sphere over m a^2, as fix nve/sphere assumes
constexpr double SPHERE_INERTIA = 0.4;
// below a tenth of the critical timestep the explicit decay of the velocity,
// (1 - dt/tau) per step, stays within a few per cent of exp(-dt/tau)
constexpr double ACCURATE_FRACTION = 0.1;
}    // namespace

FixLubContactDrag::FixLubContactDrag(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), eta_given(-1.0), eta(0.0), scale(1.0), scale_ivar(-1), rotation(true),
    origin(Origin::Lower), nlevels_respa(0), unit_critical_dt(INFINITY), eta_scaled(0.0),
    power_total(0.0), power_step(-1), nmax(0), drag(nullptr), pair_eta(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg) error->all(FLERR, "{}: keyword {} needs a value", WHERE, key);
    const std::string value = arg[iarg + 1];
    if (key == "eta") {
      if (value != "pair")
        eta_given = numeric_argument(error, FLERR, WHERE, "eta", value, above(0.0),
                                     "or 'pair' for pair lubcontact's");
    } else if (key == "scale") {
      if (value.compare(0, 2, "v_") == 0)
        scale_var = value.substr(2);
      else
        scale = numeric_argument(error, FLERR, WHERE, "scale", value, at_least(0.0), "or v_name");
    } else if (key == "rotation") {
      rotation = yes_no_argument(error, FLERR, WHERE, "rotation", value);
    } else if (key == "origin") {
      if (value != "lower" && value != "center")
        error->all(FLERR, "{}: origin must be lower or center, not {}", WHERE, value);
      origin = (value == "lower") ? Origin::Lower : Origin::Center;
    } else {
      error->all(FLERR,
                 "{}: unknown keyword {} (expected eta, scale, rotation or "
                 "origin)",
                 WHERE, key);
    }
    iarg += 2;
  }

  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "fix lubcontact/drag requires atom_style sphere (per-atom radius, rmass, omega and "
               "torque)");

  scalar_flag = 1;
  extscalar = 1;
  global_freq = 1;
  peratom_flag = 1;
  size_peratom_cols = 6;
  peratom_freq = 1;
  restart_global = 1;
  respa_level_support = 0;
  // the drag is an external force (the fluid's on the spheres): like fix
  // addforce, efield and wall, it tallies a virial only under fix_modify
  // virial yes
  virial_global_flag = virial_peratom_flag = 1;
  thermo_virial = 0;
}

FixLubContactDrag::~FixLubContactDrag()
{
  memory->destroy(drag);
}

int FixLubContactDrag::setmask()
{
  return POST_FORCE | POST_FORCE_RESPA;
}

void FixLubContactDrag::init()
{
  if (!scale_var.empty()) {
    scale_ivar = input->variable->find(scale_var.c_str());
    if (scale_ivar < 0)
      error->all(FLERR, "{}: variable {} (keyword scale) does not exist", WHERE, scale_var);
    if (!input->variable->equalstyle(scale_ivar))
      error->all(FLERR, "{}: variable {} (keyword scale) must be equal-style", WHERE, scale_var);
  }
  // without remap v an atom that crosses a moving boundary keeps the flow
  // velocity of the side it left, and the drag would pull it back
  if (domain->deform_flag && !domain->deform_vremap)
    error->all(FLERR,
               "{}: fix deform must use 'remap v' (the drag is taken against "
               "the flow velocity of where each atom is)",
               WHERE);
  resolve_eta();
  if (utils::strmatch(update->integrate_style, "^respa"))
    nlevels_respa = ((Respa *) update->integrate)->nlevels;
}

// The fluid viscosity: the eta keyword's, or the one eta of pair lubcontact.
void FixLubContactDrag::resolve_eta()
{
  pair_eta = nullptr;
  if (eta_given > 0.0) {
    eta = eta_given;
    return;
  }
  Pair *pair = force->pair_match("lubcontact", 1);
  int dim = 0;
  pair_eta = pair ? (double **) pair->extract("eta", dim) : nullptr;
  if (!pair_eta)
    error->all(FLERR,
               "{}: without the eta keyword the viscosity is pair lubcontact's, "
               "and there is no pair lubcontact: give 'eta VALUE'",
               WHERE);
  eta = pair_eta[1][1];
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (pair_eta[i][j] != eta)
        error->all(FLERR,
                   "{}: pair lubcontact's eta differs between type pairs (1 1: "
                   "{}, {} {}: {}), so it names no one fluid viscosity: give 'eta VALUE'",
                   WHERE, eta, i, j, pair_eta[i][j]);
}

void FixLubContactDrag::setup(int vflag)
{
  // the smallest critical timestep of the explicit drag over the group, for
  // eta * scale = 1 (it is inversely proportional to both)
  double local = INFINITY;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->rmass[i] <= 0.0) continue;
    const double a = atom->radius[i], m = atom->rmass[i];
    using namespace LubContact;
    local = MIN(local, critical_timestep(m, 0.0, translational_drag_coefficient(1.0, a)));
    if (rotation)
      local = MIN(
          local,
          critical_timestep(SPHERE_INERTIA * m * a * a, 0.0, rotational_drag_coefficient(1.0, a)));
  }
  MPI_Allreduce(&local, &unit_critical_dt, 1, MPI_DOUBLE, MPI_MIN, world);
  const double limit = unit_critical_dt / (eta * current_scale());
  if (update->dt > ACCURATE_FRACTION * limit && update->dt < limit && comm->me == 0)
    error->warning(FLERR,
                   "{}: the timestep {} is more than a tenth of the drag's "
                   "critical timestep {}, so the drag's decay is integrated inaccurately: "
                   "reduce the timestep",
                   WHERE, update->dt, limit);

  if (utils::strmatch(update->integrate_style, "^verlet")) {
    post_force(vflag);
  } else {
    auto respa = (Respa *) update->integrate;
    respa->copy_flevel_f(nlevels_respa - 1);
    post_force_respa(vflag, nlevels_respa - 1, 0);
    respa->copy_f_flevel(nlevels_respa - 1);
  }
}

double FixLubContactDrag::current_scale()
{
  if (scale_ivar < 0) return scale;
  const double value = input->variable->compute_equal(scale_ivar);
  check_range(error, FLERR, WHERE, "scale (variable " + scale_var + ")", value, at_least(0.0));
  return value;
}

void FixLubContactDrag::check_stability(double eta_scaled)
{
  const double limit = unit_critical_dt / eta_scaled;
  if (update->dt >= limit)
    error->all(FLERR,
               "{}: the timestep {} is above the drag's critical timestep {} "
               "(twice the fastest drag relaxation time), so the integration is unstable: reduce "
               "the timestep below {} or the scale",
               WHERE, update->dt, limit, ACCURATE_FRACTION * limit);
}

void FixLubContactDrag::post_force(int vflag)
{
  v_init(vflag);
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(drag);
    memory->create(drag, nmax, 6, "lubcontact/drag:drag");
    array_atom = drag;
  }
  if (pair_eta) eta = pair_eta[1][1];    // fix adapt may change it
  eta_scaled = current_scale() * eta;
  check_stability(eta_scaled);

  // the affine flow of the box: zero at its lower corner plus the rate of
  // that corner (LAMMPS's own streaming velocity), or zero at its centre
  const double *h = domain->h;
  using LubContact::Vec3;
  const Vec3 lower{domain->boxlo[0], domain->boxlo[1], domain->boxlo[2]};
  const Vec3 centre = lower + 0.5 * Vec3{h[0] + h[5] + h[4], h[1] + h[3], h[2]};
  const LubContact::ImposedFlow flow = (origin == Origin::Lower)
      ? LubContact::streaming_flow(domain->h_inv, domain->h_rate, domain->boxlo, domain->h_ratelo)
      : LubContact::box_flow(domain->h_inv, domain->h_rate, centre, Vec3{0.0, 0.0, 0.0});
  const Vec3 spin = LubContact::flow_spin(flow);
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};

  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) {
      for (int k = 0; k < 6; k++) drag[i][k] = 0.0;
      continue;
    }
    const Vec3 u = LubContact::flow_velocity(flow, Vec3::load(x[i]));
    const LubContact::SphereDrag d = LubContact::stokes_drag(
        eta_scaled, radius[i], Vec3::load(v[i]), Vec3::load(omega[i]), u, spin, rotation);
    LubContact::store3(f[i], Vec3::load(f[i]) + d.force);
    LubContact::store3(torque[i], Vec3::load(torque[i]) + d.torque);
    LubContact::store3(drag[i], d.force);
    LubContact::store3(drag[i] + 3, d.torque);
    // the moment of the drag about the box centre, whatever the origin, at
    // the atom's image inside the box (LAMMPS re-wraps atoms only when it
    // re-neighbours; the force is the same for every image): docs/physics.rst,
    // "The drag's stress"
    if (evflag) {
      double w[6];
      LubContact::drag_virial(
          d.force, LubContact::image_in_cell(h, domain->h_inv, periodic, Vec3::load(x[i]) - centre),
          w);
      v_tally(i, w);
    }
  }
  power_step = -1;
}

void FixLubContactDrag::post_force_respa(int vflag, int ilevel, int /*iloop*/)
{
  if (ilevel == nlevels_respa - 1) post_force(vflag);
}

// Power the drag dissipates, summed over the group: from the drag of the
// last step (only when asked for, so the steps that output nothing skip it).
double FixLubContactDrag::compute_scalar()
{
  if (!drag) return 0.0;    // before the first run
  if (power_step != update->ntimestep) {
    double local = 0.0;
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit)
        local += LubContact::drag_power(
            eta_scaled, atom->radius[i],
            {LubContact::Vec3::load(drag[i]), LubContact::Vec3::load(drag[i] + 3)});
    MPI_Allreduce(&local, &power_total, 1, MPI_DOUBLE, MPI_SUM, world);
    power_step = update->ntimestep;
  }
  return power_total;
}

/* The settings go into restart files so that a run continued with other
   ones says so; the fix has no other state. */

namespace {
enum RestartEntry { R_ETA = 0, R_SCALE, R_SCALE_IS_VARIABLE, R_ROTATION, R_ORIGIN, NRESTART };
}

void FixLubContactDrag::write_restart(FILE *fp)
{
  const double list[NRESTART] = {eta_given, scale, scale_var.empty() ? 0.0 : 1.0,
                                 rotation ? 1.0 : 0.0, origin == Origin::Lower ? 0.0 : 1.0};
  if (comm->me == 0) {
    const int size = NRESTART * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), NRESTART, fp);
  }
}

void FixLubContactDrag::restart(char *buf)
{
  const double *list = (const double *) buf;
  const bool same = list[R_ETA] == eta_given && list[R_SCALE] == scale &&
      (list[R_SCALE_IS_VARIABLE] != 0.0) == !scale_var.empty() &&
      (list[R_ROTATION] != 0.0) == rotation &&
      (list[R_ORIGIN] != 0.0) == (origin == Origin::Center);
  if (!same && comm->me == 0)
    error->warning(FLERR,
                   "fix lubcontact/drag {}: settings differ from those in the restart file (eta "
                   "{}, scale {}{}, rotation {}, origin {}); the new ones apply",
                   id, list[R_ETA] < 0.0 ? std::string("pair") : std::to_string(list[R_ETA]),
                   list[R_SCALE], list[R_SCALE_IS_VARIABLE] != 0.0 ? " (a variable)" : "",
                   list[R_ROTATION] != 0.0 ? "yes" : "no",
                   list[R_ORIGIN] != 0.0 ? "center" : "lower");
}

void *FixLubContactDrag::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "eta") == 0) return &eta;
  if (strcmp(name, "scale") == 0) return &scale;
  return nullptr;
}

double FixLubContactDrag::memory_usage()
{
  return 6.0 * nmax * sizeof(double);
}
