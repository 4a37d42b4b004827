/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: pair_style lubcontact

   Truncated, regularised lubrication (squeeze, shear, pump) between
   polydisperse spheres, linear-spring Coulomb-friction contacts with
   tangential history, and a Fredrickson-type short-range repulsion,
   in one pass over a half neighbour list.  The pair physics lives in
   lubcontact_kernels.h; this class owns the loop, the neighbour request,
   the history, the bookkeeping and the checks.  See docs/pair_lubcontact.rst.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(lubcontact,PairLubContact);
// clang-format on
#else

#ifndef LMP_PAIR_LUBCONTACT_H
#define LMP_PAIR_LUBCONTACT_H

#include "pair.h"

#include "lubcontact_compat.h"
#include "lubcontact_kernels.h"

#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {

// What the force pass knows of one interacting pair (h < h_max), as force on i.
struct LubContactPairRecord {
  int i, j;            // local/ghost indices; i is always local
  double weight;       // 1, or 0.5 when a ghost pair is also seen by another rank (newton off)
  double del[3];       // x_i - x_j
  double n[3];         // unit vector from j to i
  double h;            // surface gap (negative when overlapping)
  double vn;           // dh/dt = (v_i - v_j).n
  double dvt[3];       // tangential relative velocity of the surfaces
  double flub_n;       // squeeze force along n
  double flub_t[3];    // shear force
  double fc_n;         // contact normal force along n (0 if not touching)
  double fc_t[3];      // contact tangential force
  double frep;         // repulsion along n
  bool contact;        // h < 0
  bool below_hmin;     // h < h_min
};

class LubContactObserver {
 public:
  virtual ~LubContactObserver() LUBCONTACT_LAMMPS_DTOR_NOEXCEPT {}
  // Start of every force evaluation (setup: at run set-up); returns whether
  // this observer wants the pass's pairs (the pass is free if none does).
  virtual bool begin_pass(bigint step, bool setup) = 0;
  virtual void observe(const LubContactPairRecord &pair) = 0;
  virtual void pair_deleted() = 0;    // the observed pair style is going away
};

class PairLubContact : public Pair {
 public:
  // Per-pair extras of single(), in svector order.
  enum SingleExtra {
    S_LUB_NORMAL = 0,
    S_LUB_TANGENTIAL,
    S_CONTACT_NORMAL,
    S_CONTACT_TANGENTIAL,
    S_REPULSION,
    S_GAP,
    NSINGLE
  };
  // which form of the force loop runs: keyword kernel
  enum class Kernel { Auto, Generic, Simd };

  PairLubContact(class LAMMPS *);
  ~PairLubContact() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void setup() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void *extract(const char *, int &) override;
  void reset_dt() override;
  double memory_usage() override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;

  // Computes that need per-pair results of the force pass observe it; the
  // pass costs nothing extra while no observer is registered.
  void add_observer(class LubContactObserver *);
  void remove_observer(class LubContactObserver *);

  static constexpr int SIZE_HISTORY = 3;

 protected:
  // settings
  LubContact::Lubrication lubrication;
  LubContact::PumpForm pump_form;
  LubContact::Series series;
  LubContact::ShearVelocity shear_velocity;
  LubContact::GapScale gap_scale;
  bool lubricate_overlaps;
  bool legacy_spin;        // legacy_spin_offset: lubricate/poly's defect, for comparisons
  double overlap_limit;    // largest overlap allowed, fraction of the smaller diameter
  int estimate_flag;       // print the timestep estimate at run start
  double last_estimate, last_estimate_dt;    // what was printed last
  Kernel kernel;
  bool use_batches;        // resolved at init_style
  bool kernel_reported;    // the log has said which loop runs
  bool history_checked;    // the first run set-up has looked for lost contact histories

  // The coefficients of each type pair, type_coeff[k][i][j] (k: the row of
  // LubContact::COEFFICIENTS, lubcontact_coefficients.h): set by pair_coeff,
  // mixing and restart, read (and written by fix adapt) through extract().
  // Everything else reads them as the LubContact::PairCoefficients of
  // coefficients(i, j).
  double ***type_coeff;
  double *maxrad_type;    // largest radius of each type, for the cutoff
  LubContact::PairCoefficients coefficients(int i, int j) const;
  LubContact::PairStep pass_settings() const;

  // What the force loops read of each ordered type pair, refreshed every
  // pass; its resistance coefficients are those of the radii last seen.
  std::vector<LubContact::PairModel> models;

  double dt;
  class FixNeighHistory *fix_history;
  std::string history_id;    // ID of the history fix

  std::vector<class LubContactObserver *> observers;
  std::vector<class LubContactObserver *> active_observers;    // those that want this pass

  // The force loops (pair_lubcontact_loop.h): one pair at a time (every
  // pass: TALLY for those that tally energy and virial or feed observers),
  // or batches of the pairs of one type pair (passes that tally nothing,
  // with one radius per type), as pair_forces<Batch>.
  template <int TALLY, int NEWTON_PAIR> void eval_one_pair();
  template <int NEWTON_PAIR> void eval_batches();
  struct BatchQueues;    // the batch loop's queues of pairs
  std::unique_ptr<BatchQueues> batches;
  bool batches_apply();

  bool some_repulsion() const;    // some type pair has k_rep > 0
  void allocate();
  void order_neighbours_by_kind();
  // its scratch rows, kept between calls
  std::vector<int> kind_of_neighbour, row_copy_j, row_copy_touch;
  std::vector<double> row_copy_history;
  bigint last_list_build = -1000;    // step of the last rebuild that compute() saw
  void set_coeff(int i, int j, const double *values);
  void check_coefficients(const double *values, const std::string &where);
  static std::string coefficients_problem(const LubContact::PairCoefficients &c);
  void check_changed_coefficients();
  std::string read_parameter_file(const char *file, const char *name, double *values);
  std::string scan_parameter_file(const char *file, const char *name, double *values,
                                  int &set_line);
  void estimate_stable_timestep();
  void check_hmax_against_radii();
  void warn_if_no_history();
  void warn_of_integrators_without_rotation();
  std::vector<std::string> rotation_warned;    // the IDs of the fixes it has warned of
  const double *find_history(int i, int j) const;
  // stop: as the integration gone unstable, or at run set-up as bad input (input_fix: what to do)
  [[noreturn]] void unstable(const char *what, int i, int j, double h, const char *input_fix);
  [[noreturn]] void overlap_too_large(int i, int j, double h);
  [[noreturn]] void non_finite_force(int i);
};

}    // namespace LAMMPS_NS

#endif
#endif
