/* ----------------------------------------------------------------------
   lmp_lubcontact: the LAMMPS executable with the LubContact styles.
   Takes exactly lmp's command line.
------------------------------------------------------------------------- */

#include "lubcontact_register.h"

#include "exceptions.h"
#include "input.h"
#include "lammps.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <vector>

using namespace LAMMPS_NS;

namespace {
bool is_help_flag(const char *arg)
{
  return strcmp(arg, "-h") == 0 || strcmp(arg, "-help") == 0;
}

// LAMMPS prints -h help from inside its constructor, before any style could be
// added, so the launcher answers -h itself: the package's styles, then the
// configuration and full style lists of this LAMMPS with them registered.
void print_help(int argc, char **argv)
{
  std::vector<char *> args;
  for (int i = 0; i < argc; i++)
    if (!is_help_flag(argv[i])) args.push_back(argv[i]);
  const char *quiet[] = {"-log", "none", "-nocite", "-echo", "none"};
  for (const char *q : quiet) args.push_back(const_cast<char *>(q));
  LAMMPS *lmp = new LAMMPS((int) args.size(), args.data(), MPI_COMM_WORLD);
  lubcontact_register(lmp);
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0) {
    std::printf("\nlmp_lubcontact: LAMMPS with the LubContact package registered.\n"
                "Usage: same command line as lmp, e.g.\n"
                "  mpirun -np 2 lmp_lubcontact -in in.deck -var seed 3\n\n"
                "LubContact styles: %s\n\n",
                lubcontact_styles());
    lmp->print_config(stdout);
    std::fflush(stdout);
  }
  lmp->input->one("info styles");
  delete lmp;
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  bool help = false;
  for (int i = 1; i < argc; i++) help = help || is_help_flag(argv[i]);
  // A LAMMPS built with exceptions (every release since 2023) throws from
  // its error calls, after printing the message; end as lmp does then.
  try {
    if (help) {
      print_help(argc, argv);
    } else {
      LAMMPS *lmp = new LAMMPS(argc, argv, MPI_COMM_WORLD);
      lubcontact_register(lmp);
      lmp->input->file();
      delete lmp;
    }
  } catch (LAMMPSAbortException &) {    // one rank stopped: take the others down
    MPI_Abort(MPI_COMM_WORLD, 1);
  } catch (LAMMPSException &) {    // every rank stopped together
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Finalize();
    return 1;
  } catch (std::exception &e) {
    std::fprintf(stderr, "lmp_lubcontact: stopped by an exception: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
