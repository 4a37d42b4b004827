/* ----------------------------------------------------------------------
   LubContact package: pair_style lubcontact (see pair_lubcontact.h)
------------------------------------------------------------------------- */

#include "pair_lubcontact.h"

#include "lubcontact_checks.h"
#include "lubcontact_coefficients.h"
#include "lubcontact_compat.h"
#include "lubcontact_kernels.h"
#include "lubcontact_timestep.h"
#include "pair_lubcontact_loop.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_deform.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

// largest fraction of the stable timestep estimate that keeps results accurate
// (docs/pair_lubcontact.rst, "Stable is not accurate")
static constexpr double ACCURATE_FRACTION = 0.4;
using LubContact::dot3;
using LubContact::GapScale;
using LubContact::Lubrication;
using LubContact::PumpForm;
using LubContact::Series;
using LubContact::ShearVelocity;

using LubContact::COEFFICIENTS;
using LubContact::NCOEFF;
using LubContact::PairCoefficients;

namespace {
// the rows of the coefficients the pair style itself reads (lubcontact_coefficients.h)
constexpr int C_HMAX = LubContact::coefficient_index(&PairCoefficients::hmax);
static_assert(C_HMAX < NCOEFF, "h_max is a coefficient");
const char *const PAIR_COEFF = "pair_coeff (lubcontact)";    // where the coefficients are read
const char *const PAIR_STYLE = "pair_style lubcontact";      // where the settings are read

}    // namespace

/* ---------------------------------------------------------------------- */

PairLubContact::PairLubContact(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 1;
  restartinfo = 1;
  finitecutflag = 1;
  // the history of every listed pair is kept across rebuilds, not only of
  // pairs the neighbour build flags as touching (a standard list flags none)
  beyond_contact = 1;
  single_extra = NSINGLE;
  svector = new double[NSINGLE];

  const LubContact::PairStep defaults = LubContact::default_pair_step();
  lubrication = defaults.level;
  pump_form = defaults.form;
  series = defaults.series;
  shear_velocity = defaults.shear_velocity;
  gap_scale = defaults.gap_scale;
  lubricate_overlaps = defaults.lubricate_overlaps;
  legacy_spin = false;    // defaults.lubrication_spin_offset is zero
  overlap_limit = defaults.overlap_limit;
  estimate_flag = 1;
  kernel = Kernel::Auto;
  use_batches = kernel_reported = false;
  last_estimate = last_estimate_dt = -1.0;
  history_checked = false;
  batches.reset(new BatchQueues());

  type_coeff = nullptr;
  maxrad_type = nullptr;
  dt = update->dt;
  fix_history = nullptr;

  if (!domain->box_exist)
    error->all(FLERR,
               "pair_style lubcontact must come after the simulation box is defined "
               "(create_box or read_data): it keeps its contact history in a fix");
  // The history fix gets the same ID in every run of a deck (not one numbered
  // by how many pair styles the process made), so read_restart finds its data.
  history_id = "NEIGH_HISTORY_LUBCONTACT";
  for (int k = 2; modify->find_fix(history_id) >= 0 || modify->find_fix(history_id + "_DUMMY") >= 0;
       k++)
    history_id = "NEIGH_HISTORY_LUBCONTACT" + std::to_string(k);
  // a placeholder fix now keeps the history fix's place in the fix list,
  // so that a restart file restores it in the right order
  modify->add_fix(history_id + "_DUMMY all DUMMY");
}

/* ---------------------------------------------------------------------- */

PairLubContact::~PairLubContact()
{
  for (auto observer : observers) observer->pair_deleted();
  delete[] svector;
  modify->delete_fix(fix_history ? history_id : history_id + "_DUMMY");

  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(type_coeff);
    delete[] maxrad_type;
  }
}

/* ---------------------------------------------------------------------- */

void PairLubContact::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  active_observers.clear();
  for (auto observer : observers)
    if (observer->begin_pass(update->ntimestep, update->setupflag != 0))
      active_observers.push_back(observer);

  check_changed_coefficients();
  const int ntypes1 = atom->ntypes + 1;
  const LubContact::PairStep step = pass_settings();
  models.resize(ntypes1 * ntypes1);
  for (int it = 1; it < ntypes1; it++)
    for (int jt = 1; jt < ntypes1; jt++)
      set_coefficients(models[it * ntypes1 + jt], coefficients(it, jt), step);

  if (neighbor->ago == 0) {
    // one ordering costs about what it saves in three steps: lists rebuilt
    // more often than every five (judged by the last one) are taken as built
    if (update->ntimestep - last_list_build >= 5) order_neighbours_by_kind();
    last_list_build = update->ntimestep;
  }

  if (list->inum > 0) {
    const bool tally = evflag || !active_observers.empty();
    if (tally) {
      if (force->newton_pair)
        eval_one_pair<1, 1>();
      else
        eval_one_pair<1, 0>();
    }
#if LUBCONTACT_BATCH_WIDTH > 0
    else if (batches_apply()) {
      if (force->newton_pair)
        eval_batches<1>();
      else
        eval_batches<0>();
    }
#endif
    else {
      if (force->newton_pair)
        eval_one_pair<0, 1>();
      else
        eval_one_pair<0, 0>();
    }
  }

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ----------------------------------------------------------------------
   After each rebuild, put every atom's neighbours in the order touching,
   inside h_min, inside h_max, beyond, moving the history with them.  The
   force loop then meets each kind in one run, so its branches on the gap
   are taken the same way many times in a row until the next rebuild.
   Kept cheap for lists rebuilt every step: squared distances only, and
   rows already in order (most of them, as gaps change slowly) are left.
------------------------------------------------------------------------- */

void PairLubContact::order_neighbours_by_kind()
{
  const double *const x = atom->x[0];
  const double *const radius = atom->radius;
  const int *const type = atom->type;
  const int ntypes1 = atom->ntypes + 1;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int jnum = list->numneigh[i];
    if (jnum < 2) continue;
    int *const jlist = list->firstneigh[i];
    const LubContact::PairModel *const model_row = &models[type[i] * ntypes1];
    if (static_cast<int>(kind_of_neighbour.size()) < jnum) kind_of_neighbour.resize(jnum);
    int counts[4] = {0, 0, 0, 0};
    bool in_order = true;
    for (int jj = 0, previous = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const PairCoefficients &c = model_row[type[j]].coeff;
      const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1],
                   dz = x[3 * i + 2] - x[3 * j + 2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const int kind = LubContact::gap_kind(rsq, radius[i], radius[j], c.hmin, c.hmax, gap_scale);
      kind_of_neighbour[jj] = kind;
      counts[kind]++;
      in_order = in_order && kind >= previous;
      previous = kind;
    }
    if (in_order) continue;

    int *const touch = fix_history->firstflag[i];
    double *const history = fix_history->firstvalue[i];
    row_copy_j.assign(jlist, jlist + jnum);
    row_copy_touch.assign(touch, touch + jnum);
    row_copy_history.assign(history, history + SIZE_HISTORY * jnum);
    int next[4] = {0, counts[0], counts[0] + counts[1], counts[0] + counts[1] + counts[2]};
    for (int jj = 0; jj < jnum; jj++) {
      const int k = next[kind_of_neighbour[jj]]++;
      jlist[k] = row_copy_j[jj];
      touch[k] = row_copy_touch[jj];
      for (int c = 0; c < SIZE_HISTORY; c++)
        history[SIZE_HISTORY * k + c] = row_copy_history[SIZE_HISTORY * jj + c];
    }
  }
}

/* ---------------------------------------------------------------------- */

bool PairLubContact::some_repulsion() const
{
  for (const LubContact::PairModel &model : models)
    if (model.coeff.krep > 0.0) return true;
  return false;
}

/* ----------------------------------------------------------------------
   The batch loop runs on passes that tally nothing and whose atoms (owned
   and ghost) of each type all have one radius; type_radius[t] is then it,
   or -1 for a type without atoms here.  A pass over the atoms, as fix
   adapt or a polydisperse type may change radii at any step.
------------------------------------------------------------------------- */

bool PairLubContact::batches_apply()
{
#if LUBCONTACT_BATCH_WIDTH > 0
  if (!use_batches || evflag || !active_observers.empty()) return false;
  const double *const radius = atom->radius;
  const int *const type = atom->type;
  std::vector<double> &type_radius = batches->type_radius;
  type_radius.assign(atom->ntypes + 1, -1.0);
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) {
    double &r = type_radius[type[i]];
    if (r != radius[i]) {
      if (r >= 0.0) return false;
      r = radius[i];
    }
  }
  return true;
#else
  return false;
#endif
}

PairCoefficients PairLubContact::coefficients(int i, int j) const
{
  PairCoefficients c;
  for (int k = 0; k < NCOEFF; k++) c.*COEFFICIENTS[k].member = type_coeff[k][i][j];
  return c;
}

LubContact::PairStep PairLubContact::pass_settings() const
{
  // no history increments while LAMMPS sets up a run (forces are then
  // recomputed at the same positions)
  const LubContact::Vec3 spin_offset = legacy_spin
      ? LubContact::legacy_spin_offset(domain->h_rate, domain->yprd, domain->zprd)
      : LubContact::Vec3{0.0, 0.0, 0.0};
  return {lubrication, pump_form,     series, shear_velocity,         lubricate_overlaps,
          spin_offset, overlap_limit, dt,     update->setupflag == 0, gap_scale};
}

/* ---------------------------------------------------------------------- */

void PairLubContact::unstable(const char *what, int i, int j, double h, const char *input_fix)
{
  const std::string pair = fmt::format("pair lubcontact: {} between atoms {} and {} (gap h = "
                                       "{:.6g})",
                                       what, atom->tag[i], atom->tag[j], h);
  // formatted first: error->one(file, line, string) is the overload declared [[noreturn]]
  std::string message;
  if (update->setupflag)
    // no step has been integrated since the atoms were given (or last checked)
    message = fmt::format("{} at the set-up of the run at step {}, before any step: the input, "
                          "not the integration, is at fault: {}",
                          pair, update->ntimestep, input_fix);
  else
    message = fmt::format(
        "{} at step {}: the explicit integration has gone unstable. Reduce the timestep (the "
        "largest stable one estimated at run start is printed in the log), raise k_n or h_min, "
        "or lower the shear rate; overlap_limit = {} of the smaller diameter",
        pair, update->ntimestep, overlap_limit);
  error->one(FLERR, message);
}

void PairLubContact::overlap_too_large(int i, int j, double h)
{
  const std::string input_fix = fmt::format(
      "the spheres overlap by more than overlap_limit = {} of the smaller diameter; move them "
      "apart, make them smaller or raise overlap_limit",
      overlap_limit);
  unstable("overlap", i, j, h, input_fix.c_str());
}

static const char *const NON_FINITE_INPUT =
    "check the atoms' positions, velocities, radii and masses";

// Atom i's force has become non-finite: name the first of its pairs whose
// force single() finds non-finite (the pair loop checks only the sum).
void PairLubContact::non_finite_force(int i)
{
  const int *jlist = list->firstneigh[i];
  int first = i;    // (i has neighbours: its force is a sum over them)
  for (int jj = 0; jj < list->numneigh[i]; jj++) {
    const int j = jlist[jj] & NEIGHMASK;
    double del[3];
    for (int k = 0; k < 3; k++) del[k] = atom->x[i][k] - atom->x[j][k];
    double fforce;
    single(i, j, atom->type[i], atom->type[j], LubContact::dot3(del, del), 1.0, 1.0, fforce);
    bool finite = std::isfinite(fforce);
    for (int k = 0; k < NSINGLE; k++) finite = finite && std::isfinite(svector[k]);
    if (jj == 0) first = j;
    if (!finite) unstable("non-finite force", i, j, svector[S_GAP], NON_FINITE_INPUT);
  }
  // finite pair forces whose sum overflowed: the first neighbour stands for them
  unstable("non-finite force", i, first, NAN, NON_FINITE_INPUT);
}

/* ---------------------------------------------------------------------- */

void PairLubContact::allocate()
{
  allocated = 1;
  const int np1 = atom->ntypes + 1;
  memory->create(setflag, np1, np1, "pair:setflag");
  for (int i = 1; i < np1; i++)
    for (int j = i; j < np1; j++) setflag[i][j] = 0;
  memory->create(cutsq, np1, np1, "pair:cutsq");
  memory->create(type_coeff, NCOEFF, np1, np1, "pair:coeff");
  maxrad_type = new double[np1];
  for (int i = 0; i < np1; i++) maxrad_type[i] = 0.0;
}

/* ----------------------------------------------------------------------
   pair_style lubcontact keyword value ...
------------------------------------------------------------------------- */

void PairLubContact::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg) error->all(FLERR, "pair_style lubcontact: keyword {} needs a value", key);
    const std::string value = arg[iarg + 1];
    if (key == "lubrication") {
      if (value == "none")
        lubrication = Lubrication::None;
      else if (value == "squeeze")
        lubrication = Lubrication::Squeeze;
      else if (value == "full")
        lubrication = Lubrication::Full;
      else
        error->all(FLERR,
                   "pair_style lubcontact: lubrication must be none, squeeze or full, not {}",
                   value);
    } else if (key == "pump") {
      if (value == "seed")
        pump_form = PumpForm::Seed;
      else if (value == "kim/karrila")
        pump_form = PumpForm::KimKarrila;
      else
        error->all(FLERR, "pair_style lubcontact: pump must be seed or kim/karrila, not {}", value);
    } else if (key == "series") {
      if (value == "paper")
        series = Series::Paper;
      else if (value == "jeffrey/onishi")
        series = Series::JeffreyOnishi;
      else
        error->all(FLERR, "pair_style lubcontact: series must be paper or jeffrey/onishi, not {}",
                   value);
    } else if (key == "shear_velocity") {
      if (value == "surface")
        shear_velocity = ShearVelocity::Surface;
      else if (value == "centre")
        shear_velocity = ShearVelocity::Centre;
      else
        error->all(FLERR, "pair_style lubcontact: shear_velocity must be surface or centre, not {}",
                   value);
    } else if (key == "gap_scale") {
      if (value == "absolute")
        gap_scale = GapScale::Absolute;
      else if (value == "diameter")
        gap_scale = GapScale::PairDiameter;
      else
        error->all(FLERR, "pair_style lubcontact: gap_scale must be absolute or diameter, not {}",
                   value);
    } else if (key == "lubricate_overlaps") {
      lubricate_overlaps =
          LubContact::yes_no_argument(error, FLERR, PAIR_STYLE, "lubricate_overlaps", value);
    } else if (key == "legacy_spin_offset") {
      legacy_spin =
          LubContact::yes_no_argument(error, FLERR, PAIR_STYLE, "legacy_spin_offset", value);
    } else if (key == "overlap_limit") {
      overlap_limit = LubContact::numeric_argument(error, FLERR, PAIR_STYLE, "overlap_limit", value,
                                                   LubContact::above_up_to(0.0, 1.0),
                                                   "a fraction of the smaller diameter");
    } else if (key == "kernel") {
      if (value == "auto")
        kernel = Kernel::Auto;
      else if (value == "generic")
        kernel = Kernel::Generic;
      else if (value == "simd")
        kernel = Kernel::Simd;
      else
        error->all(FLERR, "pair_style lubcontact: kernel must be auto, generic or simd, not {}",
                   value);
    } else if (key == "estimate") {
      estimate_flag = LubContact::yes_no_argument(error, FLERR, PAIR_STYLE, "estimate", value);
    } else {
      error->all(FLERR,
                 "pair_style lubcontact: unknown keyword {} (expected lubrication, pump, series, "
                 "shear_velocity, gap_scale, lubricate_overlaps, legacy_spin_offset, "
                 "overlap_limit, kernel or estimate)",
                 key);
    }
    iarg += 2;
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J eta h_min h_max k_n k_t mu_p k_rep
   pair_coeff I J file.lubcontact name
------------------------------------------------------------------------- */

void PairLubContact::coeff(int narg, char **arg)
{
  if (narg != 4 && narg != 2 + NCOEFF)
    error->all(FLERR, "{}: expected 'I J {}' or 'I J file name', got {} arguments", PAIR_COEFF,
               LubContact::coefficient_names(), narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  double values[NCOEFF];
  if (narg == 4 && utils::is_double(arg[2]))
    error->all(FLERR,
               "{}: got 2 numbers ({} {}) where 'I J file name' or all {} coefficients '{}' were "
               "expected",
               PAIR_COEFF, arg[2], arg[3], NCOEFF, LubContact::coefficient_names());
  std::string where = PAIR_COEFF;
  if (narg == 4)
    where = read_parameter_file(arg[2], arg[3], values);
  else
    for (int k = 0; k < NCOEFF; k++)
      if (!LubContact::parse_number(arg[2 + k], values[k]))
        error->all(FLERR, "{}: {}", where,
                   LubContact::not_a_number(COEFFICIENTS[k].name, arg[2 + k]));
  check_coefficients(values, where);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      set_coeff(i, j, values);
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0)
    error->all(FLERR, "pair_coeff (lubcontact): no type pairs in {} {}", arg[0], arg[1]);
}

void PairLubContact::set_coeff(int i, int j, const double *values)
{
  for (int k = 0; k < NCOEFF; k++) type_coeff[k][i][j] = values[k];
}

// Each coefficient finite and in its range (where: the command, or file and line).
void PairLubContact::check_coefficients(const double *values, const std::string &where)
{
  const std::string problem = coefficients_problem(LubContact::coefficients_of(values));
  if (!problem.empty()) error->all(FLERR, "{}: {}", where, problem);
}

// What is wrong with a type pair's coefficients, or "" when nothing is.
std::string PairLubContact::coefficients_problem(const PairCoefficients &c)
{
  for (const LubContact::CoefficientSpec &spec : COEFFICIENTS) {
    const std::string problem =
        LubContact::range_problem(spec.name, c.*spec.member, spec.range, spec.why);
    if (!problem.empty()) return problem;
  }
  if (c.hmin >= c.hmax)
    return fmt::format("{} ({}) must be smaller than {} ({})",
                       LubContact::coefficient_name(&PairCoefficients::hmin), c.hmin,
                       LubContact::coefficient_name(&PairCoefficients::hmax), c.hmax);
  return "";
}

// pair_coeff checked the coefficients; fix adapt (or another writer through
// extract()) may have changed them since: each pass checks them again.
void PairLubContact::check_changed_coefficients()
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      const PairCoefficients c = coefficients(i, j);
      if (LubContact::coefficients_valid(c)) continue;
      error->all(FLERR,
                 "pair lubcontact: at step {}, type pair {} {}: {}; a command has changed it "
                 "since pair_coeff (fix adapt, or another writer through the pair style's "
                 "extract()): keep it in range",
                 update->ntimestep, i, j, coefficients_problem(c));
    }
}

/* Named parameter set from a parameter file: lines of a name and the
   coefficients in table order, text after '#' a comment.  Rank 0 reads the
   whole file and finds its first malformed line (too few or too many words, a
   value that is no number, a name given twice); every rank then stops
   with it, or gets the set.  Numbers are tested before they are converted,
   so no tokenizer exception is thrown.  Returns "pair_coeff (lubcontact):
   file F line N", the set's place, for the range checks. */

std::string PairLubContact::read_parameter_file(const char *file, const char *name, double *values)
{
  std::string problem;    // the first thing wrong, said by every rank
  int set_line = 0;
  if (comm->me == 0) {
    try {
      problem = scan_parameter_file(file, name, values, set_line);
    } catch (std::exception &e) {    // (from LAMMPS's file helpers; none known to throw)
      problem = fmt::format("reading parameter file {}: {}", file, e.what());
    }
  }
  int length = problem.size();
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  problem.resize(length);
  MPI_Bcast(&problem[0], length, MPI_CHAR, 0, world);
  if (length > 0) error->all(FLERR, "{}: {}", PAIR_COEFF, problem);
  MPI_Bcast(&set_line, 1, MPI_INT, 0, world);
  MPI_Bcast(values, NCOEFF, MPI_DOUBLE, 0, world);
  return fmt::format("{}: file {} line {}", PAIR_COEFF, file, set_line);
}

static bool readable(const std::string &path)
{
  FILE *fp = fopen(path.c_str(), "r");
  if (fp) fclose(fp);
  return fp != nullptr;
}

/* A parameter file: as given (relative to the working directory), else, when
   LAMMPS_POTENTIALS is set, its name (without the directories) in each of
   the directories that variable lists, separated by ':'.  The package looks
   itself, as not every LAMMPS build's utils::get_potential_file_path() does
   (Debian's looks in its own potentials folder).  Returns "" when none is
   readable, saying in tried where it looked.                              */
static std::string find_parameter_file(const std::string &file, std::string &tried)
{
  if (readable(file)) return file;
  tried = "looked for as given";
  const char *dirs = getenv("LAMMPS_POTENTIALS");
  if (!dirs || !*dirs) {
    tried += "; LAMMPS_POTENTIALS, whose directories are looked in next, is not set";
    return "";
  }
  const std::string name = file.substr(file.rfind('/') + 1);    // (npos + 1 = 0)
  tried += ", then as " + name + " in LAMMPS_POTENTIALS:";
  const std::string list = dirs;
  for (size_t start = 0; start <= list.size();) {
    size_t end = list.find(':', start);
    if (end == std::string::npos) end = list.size();
    const std::string dir = list.substr(start, end - start);
    start = end + 1;
    if (dir.empty()) continue;
    const std::string path = (dir.back() == '/' ? dir : dir + "/") + name;
    if (readable(path)) return path;
    tried += " " + path;
  }
  return "";
}

// Rank 0's part of read_parameter_file(): what is wrong, or "" with the set
// in values and its line number in set_line (and the file it came from in the log).
std::string PairLubContact::scan_parameter_file(const char *file, const char *name, double *values,
                                                int &set_line)
{
  std::string tried;
  const std::string path = find_parameter_file(file, tried);
  if (path.empty()) return fmt::format("cannot find parameter file {} ({})", file, tried);
  const std::string units = utils::get_potential_units(path, "lubcontact");
  if (!units.empty() && units != update->unit_style)
    return fmt::format("parameter file {} is for units {}, but units {} are in use", file, units,
                       update->unit_style);
  FILE *fp = fopen(path.c_str(), "r");
  if (!fp) return fmt::format("cannot open parameter file {}: {}", file, utils::getsyserror());

  std::string problem;
  std::map<std::string, int> first_line;    // of each set name
  std::string text;
  int lineno = 0;
  char chunk[1024];
  while (fgets(chunk, sizeof(chunk), fp)) {
    text += chunk;
    if (text.back() != '\n' && !feof(fp)) continue;    // the rest of a long line
    lineno++;
    const std::vector<std::string> words = utils::split_words(utils::trim_comment(text));
    text.clear();
    if (words.empty()) continue;
    const std::string at = fmt::format("file {} line {}", file, lineno);
    const int nwords = words.size();
    if (nwords != 1 + NCOEFF) {
      const std::string detail = (nwords > 1 + NCOEFF)
          ? "extra word '" + words[1 + NCOEFF] + "'"
          : "missing: " + LubContact::coefficient_names(nwords - 1);
      problem =
          fmt::format("{}: expected 'name {}', got {} word{} ({})", at,
                      LubContact::coefficient_names(), nwords, nwords == 1 ? "" : "s", detail);
      break;
    }
    auto seen = first_line.find(words[0]);
    if (seen != first_line.end()) {
      problem = fmt::format("{}: parameter set {} is defined twice (first on line {})", at,
                            words[0], seen->second);
      break;
    }
    first_line[words[0]] = lineno;
    double row[NCOEFF];
    for (int k = 0; k < NCOEFF && problem.empty(); k++)
      if (!LubContact::parse_number(words[1 + k], row[k]))
        problem =
            fmt::format("{}: {}", at, LubContact::not_a_number(COEFFICIENTS[k].name, words[1 + k]));
    if (!problem.empty()) break;
    if (words[0] == name) {
      for (int k = 0; k < NCOEFF; k++) values[k] = row[k];
      set_line = lineno;
    }
  }
  fclose(fp);
  if (problem.empty() && set_line == 0)
    problem = fmt::format("no parameter set named {} in file {}", name, file);
  if (problem.empty())
    utils::logmesg(lmp, "pair lubcontact: parameter set {} from {} line {}\n", name, path,
                   set_line);
  return problem;
}

/* ---------------------------------------------------------------------- */

void PairLubContact::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "pair lubcontact requires atom_style sphere (per-atom radius, rmass, omega and "
               "torque)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "pair lubcontact needs the velocities of ghost atoms for its relative velocities: "
               "add 'comm_modify vel yes'");

  // a deforming box moves the images of atoms across its boundaries: only
  // with remap v do their ghosts carry the velocity difference (Lees-Edwards)
  for (int k = 0; k < modify->nfix; k++) {
    auto deform = dynamic_cast<FixDeform *>(modify->fix[k]);
    if (deform && deform->remapflag != Domain::V_REMAP)
      error->all(FLERR,
                 "pair lubcontact needs 'remap v' in fix deform {}, not remap {}: the relative "
                 "velocities across the deforming boundaries need the ghost atoms' velocities "
                 "shifted by the box velocity",
                 deform->id, deform->remapflag == Domain::X_REMAP ? "x" : "none");
  }

  // a standard half list out to (largest radii + h_max), with pair history
#if LUBCONTACT_API_2022
  neighbor->add_request(this, NeighConst::REQ_HISTORY);
#else
  const int irequest = neighbor->request(this, instance_me);    // (may grow requests)
  neighbor->requests[irequest]->history = 1;
#endif

  dt = update->dt;
  // each run orders the first list it builds, as the first run of a new pair
  // style (after read_restart) does, so that the order of the sums, and with
  // it the last bits of the forces, does not depend on whether a run just
  // before (a 'run 0', say) was in this process
  last_list_build = -1000;

  if (kernel == Kernel::Simd && LUBCONTACT_BATCH_WIDTH == 0)
    error->all(
        FLERR,
        "pair_style lubcontact: kernel simd needs a build whose compiler has vector types "
        "(GCC or Clang, for x86-64 or ARM), and this is not one (use kernel auto or generic)");
  const bool batched = (kernel != Kernel::Generic) && LUBCONTACT_BATCH_WIDTH > 0;
  if (comm->me == 0 && (batched != use_batches || !kernel_reported))
    utils::logmesg(lmp, "pair lubcontact: force loop {}\n",
                   batched ? fmt::format("in batches of {} pairs ({}; kernel simd)",
                                         LUBCONTACT_BATCH_WIDTH, LUBCONTACT_BATCH_ISA)
                           : std::string("one pair at a time (kernel generic)"));
  use_batches = batched;
  kernel_reported = true;
  if (legacy_spin && comm->me == 0)
    error->warning(FLERR,
                   "pair lubcontact: legacy_spin_offset yes reproduces a defect of LAMMPS's "
                   "lubricate/poly under a deforming box (spins offset by half the tilt rate, not "
                   "the shear rate): the physics is wrong; use it only to compare with that code");

  if (fix_history == nullptr) {
    const std::string cmd = history_id + " all NEIGH_HISTORY " + std::to_string(SIZE_HISTORY);
    fix_history = (FixNeighHistory *) modify->replace_fix(history_id + "_DUMMY", cmd, 1);
    fix_history->pair = this;
  }

  // largest radius of each type sets the neighbour cutoff
  const int ntypes = atom->ntypes;
  double *local = new double[ntypes + 1];
  for (int t = 0; t <= ntypes; t++) local[t] = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = MAX(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(local, maxrad_type, ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
  delete[] local;
  // here, before the neighbour lists are set up with h_max in the cutoff
  check_hmax_against_radii();
}

/* The timestep estimate needs the mixed coefficients, which init_one() sets
   after init_style(); setup() comes after both, at every run. */

void PairLubContact::setup()
{
  if (!history_checked) warn_if_no_history();
  if (update->whichflag == 1) warn_of_integrators_without_rotation();
  if (estimate_flag) estimate_stable_timestep();
}

// The integrators of positions only (fix nve, nvt, npt, nph and their
// variants, nvt/sllod, ...): every time-integrating fix style but those for
// spheres, rigid bodies and prescribed motion.
static bool integrates_no_rotation(const std::string &style)
{
  for (const char *rotating : {"sphere", "rigid", "move"})
    if (style.find(rotating) != std::string::npos) return false;
  return true;
}

// Such an integrator ignores the torques of the style, if it makes any
// (shear and pump lubrication, or friction): said once per fix.
void PairLubContact::warn_of_integrators_without_rotation()
{
  bool torques = false;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      const PairCoefficients c = coefficients(i, j);
      torques = torques || (lubrication == Lubrication::Full && c.eta > 0.0) ||
          (c.kt > 0.0 && c.mu > 0.0);
    }
  if (!torques) return;
  for (int k = 0; k < modify->nfix; k++) {
    const Fix *fix = modify->fix[k];
    if (!fix->time_integrate || !integrates_no_rotation(fix->style)) continue;
    bool warned = false;
    for (const std::string &id : rotation_warned) warned = warned || id == fix->id;
    if (warned) continue;
    rotation_warned.push_back(fix->id);
    if (comm->me == 0)
      error->warning(FLERR,
                     "pair lubcontact: fix {} ({}) integrates the positions but not the "
                     "rotations, so it ignores the torques of the shear and pump lubrication and "
                     "of the tangential contacts: use fix nve/sphere (or another sphere "
                     "integrator) to integrate both",
                     fix->id, fix->style);
  }
}

// At the first run set-up (lists and histories are in place): touching pairs
// with friction whose tangential histories are all zero have none, which is
// what a data file gives.  Said once; later contacts start from zero rightly.
void PairLubContact::warn_if_no_history()
{
  history_checked = true;
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  double local[2] = {0.0, 0.0}, total[2];    // such pairs, those of them with a history
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int it = type[i], jt = type[j];
      double del[3];
      for (int k = 0; k < 3; k++) del[k] = x[i][k] - x[j][k];
      const double radsum = radius[i] + radius[j];
      const PairCoefficients c = coefficients(it, jt);
      if (dot3(del, del) >= radsum * radsum || c.mu <= 0.0 || c.kt <= 0.0) continue;
      // with newton off a pair with a ghost is also on the ghost's own rank
      const double w = (j < atom->nlocal || force->newton_pair) ? 1.0 : 0.5;
      const double *u = &fix_history->firstvalue[i][SIZE_HISTORY * jj];
      local[0] += w;
      if (u[0] != 0.0 || u[1] != 0.0 || u[2] != 0.0) local[1] += w;
    }
  }
  MPI_Allreduce(local, total, 2, MPI_DOUBLE, MPI_SUM, world);
  if (total[0] > 0.0 && total[1] == 0.0 && comm->me == 0)
    error->warning(FLERR,
                   "pair lubcontact: touching pairs with friction ({:.0f}) start without "
                   "tangential contact history, so their tangential contact forces start from "
                   "0: data files (write_data, read_data) do not hold it, restart files "
                   "(write_restart, read_restart) do",
                   total[0]);
}

// The series need h_eff / a < 1: h_max must stay below the smallest radius.
// (Over the type pairs set by pair_coeff: mixed ones, set later, lie between.
// With gap_scale diameter the smallest sphere's gap to the largest is the
// widest against its radius; maxrad_type is set before this is called.)
void PairLubContact::check_hmax_against_radii()
{
  double local_min = INFINITY, min_radius, max_radius = 0.0;
  for (int i = 0; i < atom->nlocal; i++) local_min = MIN(local_min, atom->radius[i]);
  MPI_Allreduce(&local_min, &min_radius, 1, MPI_DOUBLE, MPI_MIN, world);
  for (int t = 1; t <= atom->ntypes; t++) max_radius = MAX(max_radius, maxrad_type[t]);
  double max_value = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j]) max_value = MAX(max_value, type_coeff[C_HMAX][i][j]);
  const double max_hmax = LubContact::pair_gap_length(max_value, min_radius, max_radius, gap_scale);
  if (max_hmax >= min_radius)
    error->all(FLERR,
               "pair lubcontact: h_max {} must be smaller than the smallest sphere radius {} "
               "(the lubrication series hold for gaps small against the radius)",
               max_hmax, min_radius);
}

/* ---------------------------------------------------------------------- */

double PairLubContact::init_one(int i, int j)
{
  double values[NCOEFF];
  for (int k = 0; k < NCOEFF; k++) {
    if (setflag[i][j] == 0)    // mixed anew at every init, so that fix adapt of I I carries over
      type_coeff[k][i][j] =
          LubContact::mix_coefficient(k, type_coeff[k][i][i], type_coeff[k][j][j]);
    values[k] = type_coeff[k][i][j];
  }
  set_coeff(j, i, values);
  return LubContact::pair_cutoff(type_coeff[C_HMAX][i][j], maxrad_type[i], maxrad_type[j],
                                 gap_scale);
}

/* ----------------------------------------------------------------------
   Largest stable timestep of the explicit integration: the smallest over
   the type pairs of LubContact::stable_timestep() (lubcontact_timestep.h)
   of the lightest sphere of each type.
------------------------------------------------------------------------- */

void PairLubContact::estimate_stable_timestep()
{
  using namespace LubContact;
  const int ntypes = atom->ntypes;
  double *local = new double[2 * (ntypes + 1)];
  double *lightest = new double[2 * (ntypes + 1)];    // mass, then radius, per type
  for (int t = 0; t < 2 * (ntypes + 1); t++) local[t] = INFINITY;
  for (int i = 0; i < atom->nlocal; i++) {
    const int t = atom->type[i];
    if (atom->rmass[i] < local[t]) {
      local[t] = atom->rmass[i];
      local[ntypes + 1 + t] = atom->radius[i];
    }
  }
  MPI_Allreduce(local, lightest, 2 * (ntypes + 1), MPI_DOUBLE, MPI_MIN, world);

  const PairStep step = pass_settings();
  double dt_stable = INFINITY;
  int worst_i = 0, worst_j = 0;
  const char *worst_mode = "";
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      const double mi = lightest[i], mj = lightest[j];
      const double ai = lightest[ntypes + 1 + i], aj = lightest[ntypes + 1 + j];
      if (!std::isfinite(mi) || !std::isfinite(mj)) continue;    // type has no atoms
      const TimestepLimit limit = stable_timestep(mi, ai, mj, aj, coefficients(i, j), step);
      if (limit.dt < dt_stable) {
        dt_stable = limit.dt;
        worst_i = i;
        worst_j = j;
        worst_mode = timestep_mode_name(limit.mode);
      }
    }
  delete[] local;
  delete[] lightest;
  if (!std::isfinite(dt_stable)) return;
  // say it again only when something changed
  if (dt_stable == last_estimate && update->dt == last_estimate_dt) return;
  last_estimate = dt_stable;
  last_estimate_dt = update->dt;

  if (comm->me == 0)
    utils::logmesg(lmp,
                   "pair lubcontact: estimated largest stable timestep {:.4g} (limited by the {} "
                   "of types {} {} at h_min); timestep is {:.4g}\n",
                   dt_stable, worst_mode, worst_i, worst_j, update->dt);
  if (update->dt > dt_stable)
    error->warning(FLERR,
                   "pair lubcontact: timestep {:.4g} exceeds the estimated largest stable "
                   "timestep {:.4g}; the run is likely to go unstable",
                   update->dt, dt_stable);
  else if (update->dt > ACCURATE_FRACTION * dt_stable)
    error->warning(FLERR,
                   "pair lubcontact: timestep {:.4g} is stable but more than {} of the estimated "
                   "largest stable timestep {:.4g}; accuracy is lost well before stability "
                   "(docs/performance.md): use at most {:.4g}",
                   update->dt, ACCURATE_FRACTION, dt_stable, ACCURATE_FRACTION * dt_stable);
}

/* ---------------------------------------------------------------------- */

void PairLubContact::write_restart_settings(FILE *fp)
{
  const int forms[7] = {static_cast<int>(lubrication), static_cast<int>(pump_form),
                        static_cast<int>(series),      static_cast<int>(shear_velocity),
                        lubricate_overlaps ? 1 : 0,    legacy_spin ? 1 : 0,
                        static_cast<int>(gap_scale)};
  fwrite(forms, sizeof(int), 7, fp);
  fwrite(&overlap_limit, sizeof(double), 1, fp);
  fwrite(&estimate_flag, sizeof(int), 1, fp);
}

void PairLubContact::read_restart_settings(FILE *fp)
{
  int forms[7];
  if (comm->me == 0) {
    utils::sfread(FLERR, forms, sizeof(int), 7, fp, nullptr, error);
    utils::sfread(FLERR, &overlap_limit, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &estimate_flag, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(forms, 7, MPI_INT, 0, world);
  lubrication = static_cast<Lubrication>(forms[0]);
  pump_form = static_cast<PumpForm>(forms[1]);
  series = static_cast<Series>(forms[2]);
  shear_velocity = static_cast<ShearVelocity>(forms[3]);
  lubricate_overlaps = (forms[4] != 0);
  legacy_spin = (forms[5] != 0);
  gap_scale = static_cast<GapScale>(forms[6]);
  MPI_Bcast(&overlap_limit, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&estimate_flag, 1, MPI_INT, 0, world);
}

void PairLubContact::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  // the count first, so that a file written with another coefficient table
  // is refused instead of read out of step
  const int ncoeff = NCOEFF;
  fwrite(&ncoeff, sizeof(int), 1, fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        double values[NCOEFF];
        for (int k = 0; k < NCOEFF; k++) values[k] = type_coeff[k][i][j];
        fwrite(values, sizeof(double), NCOEFF, fp);
      }
    }
}

void PairLubContact::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  int ncoeff = 0;
  if (comm->me == 0) utils::sfread(FLERR, &ncoeff, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&ncoeff, 1, MPI_INT, 0, world);
  if (ncoeff != NCOEFF)
    error->all(FLERR,
               "pair lubcontact: the restart file holds {} coefficients per type pair, this "
               "build has {}; it was written by another version of the package",
               ncoeff, NCOEFF);
  allocate();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (comm->me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        double values[NCOEFF];
        if (comm->me == 0) utils::sfread(FLERR, values, sizeof(double), NCOEFF, fp, nullptr, error);
        MPI_Bcast(values, NCOEFF, MPI_DOUBLE, 0, world);
        set_coeff(i, j, values);
      }
    }
}

/* ----------------------------------------------------------------------
   One pair, for compute pair/local: returns the contact spring energy,
   fforce = normal force / r, and in svector the parts of the force.
   The history is read, never changed.
------------------------------------------------------------------------- */

double PairLubContact::single(int i, int j, int itype, int jtype, double rsq,
                              double /*factor_coul*/, double /*factor_lj*/, double &fforce)
{
  using namespace LubContact;
  for (int k = 0; k < NSINGLE; k++) svector[k] = 0.0;
  fforce = 0.0;

  const double ai = atom->radius[i], aj = atom->radius[j];
  const double h = std::sqrt(rsq) - ai - aj;
  svector[S_GAP] = h;
  PairStep step = pass_settings();
  step.update_history = false;
  PairModel model;
  set_coefficients(model, coefficients(itype, jtype), step);
  set_radii(model, ai, aj, step);
  if (h >= model.hmax) return 0.0;
  const Vec3 wi = Vec3::load(atom->omega[i]), wj = Vec3::load(atom->omega[j]);
  PairState<double> pair;
  pair.del = Vec3::load(atom->x[i]) - Vec3::load(atom->x[j]);
  pair.rsq = rsq;
  pair.vr = Vec3::load(atom->v[i]) - Vec3::load(atom->v[j]);
  pair.wsum = ai * wi + aj * wj;
  pair.dw = wi - wj;
  // the stored history of this pair: in i's row, or negated in j's row
  pair.history = {0.0, 0.0, 0.0};
  if (const double *stored = find_history(i, j))
    pair.history = Vec3::load(stored);
  else if (const double *stored_by_j = find_history(j, i))
    pair.history = (-1.0) * Vec3::load(stored_by_j);
  const PairResult<double> out = pair_forces(pair, model, step);

  svector[S_LUB_NORMAL] = out.flub_n;
  svector[S_LUB_TANGENTIAL] = std::sqrt(dot(out.flub_t, out.flub_t));
  svector[S_CONTACT_NORMAL] = out.fc_n;
  svector[S_CONTACT_TANGENTIAL] = std::sqrt(dot(out.fc_t, out.fc_t));
  svector[S_REPULSION] = out.frep;
  fforce = (out.flub_n + out.fc_n + out.frep) / std::sqrt(rsq);
  return out.contact ? contact_energy(model.coeff.kn, model.coeff.kt, -h, out.history) : 0.0;
}

// History of pair (i, j) as stored in local atom i's neighbour row, or null.
const double *PairLubContact::find_history(int i, int j) const
{
  if (i >= atom->nlocal || !list || !fix_history) return nullptr;
  const int *jlist = list->firstneigh[i];
  const int jnum = list->numneigh[i];
  for (int jj = 0; jj < jnum; jj++)
    if ((jlist[jj] & NEIGHMASK) == j) return &fix_history->firstvalue[i][SIZE_HISTORY * jj];
  return nullptr;
}

/* ---------------------------------------------------------------------- */

void *PairLubContact::extract(const char *name, int &dim)
{
  dim = 2;
  for (int k = 0; k < NCOEFF; k++)
    if (COEFFICIENTS[k].adaptable && strcmp(name, COEFFICIENTS[k].name) == 0)
      return (void *) type_coeff[k];
  return nullptr;
}

void PairLubContact::reset_dt()
{
  dt = update->dt;
}

void PairLubContact::add_observer(LubContactObserver *observer)
{
  for (auto known : observers)
    if (known == observer) return;
  observers.push_back(observer);
}

void PairLubContact::remove_observer(LubContactObserver *observer)
{
  for (auto it = observers.begin(); it != observers.end(); ++it)
    if (*it == observer) {
      observers.erase(it);
      return;
    }
}

double PairLubContact::memory_usage()
{
  const double n = atom->ntypes + 1;
  double bytes = Pair::memory_usage() + NCOEFF * n * n * sizeof(double) + n * sizeof(double) +
      static_cast<double>(models.size()) * sizeof(LubContact::PairModel);
#if LUBCONTACT_BATCH_WIDTH > 0
  bytes += static_cast<double>(batches->storage.size()) * sizeof(double) +
      static_cast<double>(batches->queues.size()) * sizeof(BatchQueues::Queue);
#endif
  return bytes;
}

double PairLubContact::atom2cut(int i)
{
  const double ai = atom->radius[i];
  double cut = 0.0;
  for (int t = 1; t <= atom->ntypes; t++)
    cut =
        MAX(cut, LubContact::pair_cutoff(type_coeff[C_HMAX][atom->type[i]][t], ai, ai, gap_scale));
  return cut;
}

double PairLubContact::radii2cut(double r1, double r2)
{
  double cut = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++)
      cut = MAX(cut, LubContact::pair_cutoff(type_coeff[C_HMAX][i][j], r1, r2, gap_scale));
  return cut;
}
