/* ----------------------------------------------------------------------
   LubContact package: compute lubcontact/micro
------------------------------------------------------------------------- */

#include "compute_lubcontact_micro.h"

#include "domain.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "lubcontact_checks.h"
#include "math_eigen.h"
#include "memory.h"
#include "update.h"
#include "variable.h"

#include <climits>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;

static const char *const WHERE = "compute lubcontact/micro";

ComputeLubContactMicro::ComputeLubContactMicro(LAMMPS *lmp, int narg, char **arg) :
    ComputeLubContact(lmp, narg, arg), fc_min(0.0), stress_min(0.0), nbins(0), pdf_lo(0.0),
    pdf_hi(0.0), pdf(nullptr), array_step(-1)
{
  using namespace LubContact;    // the argument checks
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "fc_min") {
      if (iarg + 2 > narg)
        error->all(FLERR, "compute lubcontact/micro: keyword fc_min needs a force value");
      fc_min = numeric_argument(error, FLERR, WHERE, "fc_min", arg[iarg + 1], at_least(0.0));
      iarg += 2;
    } else if (key == "stress_min") {
      if (iarg + 2 > narg)
        error->all(FLERR,
                   "compute lubcontact/micro: keyword stress_min needs a stress value "
                   "or v_name");
      if (std::strncmp(arg[iarg + 1], "v_", 2) == 0 && arg[iarg + 1][2] != '\0')
        stress_min_variable = arg[iarg + 1] + 2;
      else
        stress_min =
            numeric_argument(error, FLERR, WHERE, "stress_min", arg[iarg + 1], at_least(0.0));
      iarg += 2;
    } else if (key == "pdf") {
      if (iarg + 4 > narg)
        error->all(FLERR, "compute lubcontact/micro: keyword pdf needs h_lo h_hi nbins");
      pdf_lo = numeric_argument(error, FLERR, WHERE, "pdf h_lo", arg[iarg + 1], any_number());
      pdf_hi = numeric_argument(error, FLERR, WHERE, "pdf h_hi", arg[iarg + 2], any_number());
      nbins = static_cast<int>(numeric_argument(error, FLERR, WHERE, "pdf nbins", arg[iarg + 3],
                                                integer_in(1.0, INT_MAX)));
      if (pdf_hi <= pdf_lo)
        error->all(FLERR, "{}: pdf h_hi ({}) must be larger than h_lo ({})", WHERE, pdf_hi, pdf_lo);
      // the bin width, which the bin centres and the density divide by
      check_range(error, FLERR, WHERE, "pdf h_hi - h_lo", pdf_hi - pdf_lo, above(0.0));
      iarg += 4;
    } else {
      error->all(
          FLERR,
          "compute lubcontact/micro: unknown keyword {} (expected fc_min, stress_min or pdf)", key);
    }
  }

  vector_flag = 1;
  size_vector = NENTRY;
  extvector = 0;
  vector = new double[NENTRY];
  if (nbins > 0) {
    array_flag = 1;
    size_array_rows = nbins;
    size_array_cols = 3;
    extarray = 0;
    memory->create(pdf, nbins, 3, "lubcontact/micro:pdf");
    for (int b = 0; b < nbins; b++) pdf[b][0] = pdf_lo + (b + 0.5) * (pdf_hi - pdf_lo) / nbins;
    array = pdf;
    hist_local.assign(nbins, 0.0);
  }
  reset_sums();
}

ComputeLubContactMicro::~ComputeLubContactMicro()
{
  delete[] vector;
  memory->destroy(pdf);
}

void ComputeLubContactMicro::init()
{
  ComputeLubContact::init();
  if (stress_min_variable.empty()) return;
  stress_min_index = input->variable->find(stress_min_variable.c_str());
  if (stress_min_index < 0)
    error->all(FLERR, "{}: variable {} of keyword stress_min does not exist", WHERE,
               stress_min_variable);
  if (!input->variable->equalstyle(stress_min_index))
    error->all(FLERR, "{}: variable {} of keyword stress_min must be equal-style", WHERE,
               stress_min_variable);
}

// A variable threshold is evaluated once per observed pass, before its pairs.
bool ComputeLubContactMicro::begin_pass(bigint step, bool setup)
{
  if (!ComputeLubContact::begin_pass(step, setup)) return false;
  if (!stress_min_variable.empty()) {
    stress_min = input->variable->compute_equal(stress_min_index);
    LubContact::check_range(error, FLERR, WHERE,
                            "stress_min (variable " + stress_min_variable + ")", stress_min,
                            LubContact::at_least(0.0));
  }
  volume = domain->xprd * domain->yprd * domain->zprd;
  return true;
}

void ComputeLubContactMicro::reset_sums()
{
  std::memset(sums, 0, sizeof(sums));
  for (auto &count : hist_local) count = 0.0;
}

void ComputeLubContactMicro::observe(const LubContactPairRecord &p)
{
  if (!in_group(p)) return;
  const double w = p.weight;
  sums[S_NHMAX] += w;
  if (p.below_hmin) sums[S_NHMIN] += w;
  for (int m = 0; m < 6; m++) sums[S_NN + m] += w * p.n[VOIGT_ROW[m]] * p.n[VOIGT_COL[m]];
  if (p.contact) {
    const double fc_t2 = p.fc_t[0] * p.fc_t[0] + p.fc_t[1] * p.fc_t[1] + p.fc_t[2] * p.fc_t[2];
    const double fc = std::sqrt(p.fc_n * p.fc_n + fc_t2);
    // the contact's stress, |r| |F| / V, as Ness & Sun threshold it
    const double r = std::sqrt(p.del[0] * p.del[0] + p.del[1] * p.del[1] + p.del[2] * p.del[2]);
    if (fc > fc_min && r * fc > stress_min * volume) {
      sums[S_NC] += w;
      for (int m = 0; m < 6; m++) sums[S_NCNN + m] += w * p.n[VOIGT_ROW[m]] * p.n[VOIGT_COL[m]];
    }
  }
  sums[S_GAP] += w * p.h;
  sums[S_VN] += w * std::fabs(p.vn);
  sums[S_VT] += w * std::sqrt(p.dvt[0] * p.dvt[0] + p.dvt[1] * p.dvt[1] + p.dvt[2] * p.dvt[2]);
  sums[p.vn > 0.0 ? S_OPEN : S_CLOSE] += w;
  if (nbins > 0 && p.h >= pdf_lo && p.h < pdf_hi) {
    int bin = static_cast<int>((p.h - pdf_lo) / (pdf_hi - pdf_lo) * nbins);
    if (bin >= nbins) bin = nbins - 1;
    hist_local[bin] += w;
  }
}

void ComputeLubContactMicro::compute_vector()
{
  invoked_vector = update->ntimestep;
  require_current_pass();

  double total[NSUM];
  MPI_Allreduce(sums, total, NSUM, MPI_DOUBLE, MPI_SUM, world);
  const double natoms = static_cast<double>(group->count(igroup));
  const double per_particle = (natoms > 0.0) ? 2.0 / natoms : 0.0;
  const double npairs = total[S_NHMAX], ncontacts = total[S_NC];

  vector[Z_CONTACT] = per_particle * ncontacts;
  vector[Z_HMIN] = per_particle * total[S_NHMIN];
  vector[Z_HMAX] = per_particle * npairs;
  // A = <nn> - I/3 over the pairs (2/(Z N) sum nn = sum nn / npairs)
  for (int m = 0; m < 6; m++) {
    const double isotropic = (m < 3) ? 1.0 / 3.0 : 0.0;
    vector[FABRIC + m] = (npairs > 0.0) ? total[S_NN + m] / npairs - isotropic : 0.0;
    vector[FABRIC_CONTACT + m] = (ncontacts > 0.0) ? total[S_NCNN + m] / ncontacts - isotropic
                                                   : 0.0;
  }
  vector[MEAN_GAP] = (npairs > 0.0) ? total[S_GAP] / npairs : 0.0;
  vector[MEAN_VN] = (npairs > 0.0) ? total[S_VN] / npairs : 0.0;
  vector[MEAN_VT] = (npairs > 0.0) ? total[S_VT] / npairs : 0.0;
  vector[N_OPENING] = total[S_OPEN];
  vector[N_CLOSING] = total[S_CLOSE];

  const double *a = &vector[FABRIC];
  const double fabric[3][3] = {{a[0], a[3], a[4]}, {a[3], a[1], a[5]}, {a[4], a[5], a[2]}};
  double principal[3], axes[3][3];
  // LAMMPS's Jacobi solver: eigenvalues largest first (its default order in
  // every release), eigenvector k in column k
  if (MathEigen::jacobi3(fabric, principal, axes) != 0)
    error->all(FLERR, "{}: the eigen-decomposition of the fabric tensor did not converge", WHERE);
  for (int k = 0; k < 3; k++) vector[FABRIC_PRINCIPAL + k] = principal[k];
  double angle = std::atan2(axes[1][0], axes[0][0]) * 180.0 / LubContact::PI;
  // an axis, not a direction: fold into (-90, 90]
  if (angle > 90.0) angle -= 180.0;
  if (angle <= -90.0) angle += 180.0;
  vector[FABRIC_ANGLE] = (npairs > 0.0) ? angle : 0.0;
}

void ComputeLubContactMicro::compute_array()
{
  invoked_array = update->ntimestep;
  require_current_pass();
  std::vector<double> hist(nbins);
  MPI_Allreduce(hist_local.data(), hist.data(), nbins, MPI_DOUBLE, MPI_SUM, world);
  double in_range = 0.0;
  for (double count : hist) in_range += count;
  const double width = (pdf_hi - pdf_lo) / nbins;
  for (int b = 0; b < nbins; b++) {
    pdf[b][1] = (in_range > 0.0) ? hist[b] / (in_range * width) : 0.0;
    pdf[b][2] = hist[b];
  }
}
