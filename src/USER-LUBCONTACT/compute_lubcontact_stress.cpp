/* ----------------------------------------------------------------------
   LubContact package: compute lubcontact/stress
------------------------------------------------------------------------- */

#include "compute_lubcontact_stress.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "lubcontact_checks.h"
#include "lubcontact_flow.h"
#include "memory.h"
#include "update.h"

#include <cstring>
#include <string>

using namespace LAMMPS_NS;

ComputeLubContactStress::ComputeLubContactStress(LAMMPS *lmp, int narg, char **arg) :
    ComputeLubContact(lmp, narg, arg), kinetic_flag(0), result(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "kinetic") {
      if (iarg + 2 > narg)
        error->all(FLERR, "compute lubcontact/stress: keyword kinetic needs yes or no");
      kinetic_flag = LubContact::yes_no_argument(error, FLERR, "compute lubcontact/stress",
                                                 "kinetic", arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "compute lubcontact/stress: unknown keyword {} (expected kinetic)", key);
    }
  }

  array_flag = 1;
  size_array_rows = NPAIRROWS + kinetic_flag;
  size_array_cols = NCOLS;
  extarray = 0;
  memory->create(result, size_array_rows, NCOLS, "lubcontact/stress:result");
  reset_sums();
  array = result;
}

ComputeLubContactStress::~ComputeLubContactStress()
{
  memory->destroy(result);
}

void ComputeLubContactStress::reset_sums()
{
  std::memset(virial_local, 0, sizeof(virial_local));
}

void ComputeLubContactStress::observe(const LubContactPairRecord &p)
{
  if (!in_group(p)) return;
  const double lub[3] = {p.flub_n * p.n[0] + p.flub_t[0], p.flub_n * p.n[1] + p.flub_t[1],
                         p.flub_n * p.n[2] + p.flub_t[2]};
  const int opening_or_closing = (p.vn > 0.0) ? LUB_OPENING : LUB_CLOSING;
  for (int m = 0; m < 6; m++) {
    const double r = p.weight * p.del[VOIGT_ROW[m]];
    const int k = VOIGT_COL[m];
    virial_local[LUB_NORMAL][m] += r * p.flub_n * p.n[k];
    virial_local[LUB_TANGENTIAL][m] += r * p.flub_t[k];
    virial_local[opening_or_closing][m] += r * lub[k];
    virial_local[CONTACT_NORMAL][m] += r * p.fc_n * p.n[k];
    virial_local[CONTACT_TANGENTIAL][m] += r * p.fc_t[k];
    virial_local[REPULSION][m] += r * p.frep * p.n[k];
  }
}

// Kinetic virial sum m v' v' with v' the velocity relative to the streaming
// profile of a deforming box (as compute temp/deform takes it off).
void ComputeLubContactStress::kinetic_virial(double *w)
{
  using LubContact::Vec3;
  double **x = atom->x, **v = atom->v;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  const LubContact::ImposedFlow flow =
      LubContact::streaming_flow(domain->h_inv, domain->h_rate, domain->boxlo, domain->h_ratelo);
  double local[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double vp[3];
    LubContact::store3(vp, Vec3::load(v[i]) - LubContact::flow_velocity(flow, Vec3::load(x[i])));
    for (int m = 0; m < 6; m++) local[m] += rmass[i] * vp[VOIGT_ROW[m]] * vp[VOIGT_COL[m]];
  }
  MPI_Allreduce(local, w, 6, MPI_DOUBLE, MPI_SUM, world);
}

void ComputeLubContactStress::compute_array()
{
  invoked_array = update->ntimestep;
  require_current_pass();

  double w[NPAIRROWS][6];
  MPI_Allreduce(&virial_local[0][0], &w[0][0], NPAIRROWS * 6, MPI_DOUBLE, MPI_SUM, world);
  for (int m = 0; m < 6; m++) {
    w[LUBRICATION][m] = w[LUB_NORMAL][m] + w[LUB_TANGENTIAL][m];
    w[CONTACT][m] = w[CONTACT_NORMAL][m] + w[CONTACT_TANGENTIAL][m];
    w[TOTAL][m] = w[LUBRICATION][m] + w[CONTACT][m] + w[REPULSION][m];
  }

  // stress = -virial / V (positive shear stress under positive shear);
  // pressure = trace(virial) / 3V, as LAMMPS's (compressive positive)
  const double volume = domain->xprd * domain->yprd * domain->zprd;
  auto store = [&](int row, const double *virial) {
    for (int m = 0; m < 6; m++) result[row][m] = -virial[m] / volume;
    result[row][6] = (virial[0] + virial[1] + virial[2]) / (3.0 * volume);
  };
  for (int row = 0; row < NPAIRROWS; row++) store(row, w[row]);
  if (kinetic_flag) {
    double wk[6];
    kinetic_virial(wk);
    store(KINETIC, wk);
  }
}
