/* ----------------------------------------------------------------------
   LubContact package: common base of the lubcontact computes
------------------------------------------------------------------------- */

#include "compute_lubcontact.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeLubContact::ComputeLubContact(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), pass_step(-1)
{
  // LAMMPS then tells (matchstep) on which steps thermo, fixes and dumps will
  // invoke the compute; the pair's force pass records its pairs only on those,
  // at run set-up and on a run's last step (for reading after the run)
  timeflag = 1;
}

ComputeLubContact::~ComputeLubContact()
{
  if (pair) pair->remove_observer(this);
}

void ComputeLubContact::init()
{
  auto found = dynamic_cast<PairLubContact *>(force->pair_match("lubcontact", 1));
  if (!found)
    error->all(FLERR,
               "compute {} requires pair_style lubcontact (alone or once in pair_style hybrid)",
               style);
  if (found != pair) {
    pair = found;
    pair->add_observer(this);
    pass_step = -1;
  }
}

bool ComputeLubContact::in_group(const LubContactPairRecord &p) const
{
  return (atom->mask[p.i] & groupbit) && (atom->mask[p.j] & groupbit);
}

bool ComputeLubContact::begin_pass(bigint step, bool setup)
{
  if (!setup && step != update->laststep && !matchstep(step)) return false;
  pass_step = step;
  reset_sums();
  return true;
}

void ComputeLubContact::require_current_pass()
{
  if (pass_step != update->ntimestep)
    error->all(FLERR,
               "compute {} reads the force pass of pair lubcontact, but the last pass was at "
               "step {} and this is step {}: use it in thermo output, fix ave/time, fix print or "
               "dumps, which tell LAMMPS in advance on which steps they need it, and read it "
               "between runs only after a run (a 'run 0' under fix deform has no Lees-Edwards "
               "shift: use 'run 1')",
               style, pass_step, update->ntimestep);
}
