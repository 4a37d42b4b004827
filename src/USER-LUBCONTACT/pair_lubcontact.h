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

#include <string>
#include <vector>

namespace LAMMPS_NS {

// What the force pass knows of one interacting pair (h < h_max), as force on i.
struct LubContactPairRecord {
  int i, j;              // local/ghost indices; i is always local
  double weight;         // 1, or 0.5 when a ghost pair is also seen by another rank (newton off)
  double del[3];         // x_i - x_j
  double n[3];           // unit vector from j to i
  double h;              // surface gap (negative when overlapping)
  double vn;             // dh/dt = (v_i - v_j).n
  double dvt[3];         // tangential relative velocity of the surfaces
  double flub_n;         // squeeze force along n
  double flub_t[3];      // shear force
  double fc_n;           // contact normal force along n (0 if not touching)
  double fc_t[3];        // contact tangential force
  double frep;           // repulsion along n
  bool contact;          // h < 0
  bool below_hmin;       // h < h_min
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
  enum SingleExtra { S_LUB_NORMAL = 0, S_LUB_TANGENTIAL, S_CONTACT_NORMAL, S_CONTACT_TANGENTIAL,
                     S_REPULSION, S_GAP, NSINGLE };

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

  // Parameters of a type pair, public for the computes.
  double hmin_of(int itype, int jtype) const { return hmin[itype][jtype]; }
  double hmax_of(int itype, int jtype) const { return hmax[itype][jtype]; }
  double kn_of(int itype, int jtype) const { return kn[itype][jtype]; }
  class FixNeighHistory *history_fix() const { return fix_history; }

  static constexpr int SIZE_HISTORY = 3;
  enum Kernel { KERNEL_AUTO = 0, KERNEL_GENERIC, KERNEL_AVX2, KERNEL_AVX512 };

 protected:
  // settings
  int lubrication_level;    // LubContact::Lubrication
  int pump_form;            // LubContact::PumpForm
  double overlap_limit;     // largest overlap allowed, fraction of the smaller diameter
  int estimate_flag;        // print the timestep estimate at run start
  double last_estimate, last_estimate_dt;    // what was printed last
  int kernel;               // Kernel: which build of the force loop to run
  bool use_avx2, use_avx512;    // resolved at init_style
  bool kernel_reported;     // the log has said which loop runs
  bool history_checked;     // the first run set-up has looked for lost contact histories

  // per type pair coefficients
  double **eta, **hmin, **hmax, **kn, **kt, **mu, **krep;
  double *maxrad_type;    // largest radius of each type, for the cutoff

  // what the pair loop reads per type pair, in one contiguous row (refilled
  // each pass, since fix adapt may change the coefficients), with the
  // resistance coefficients of the radii last seen as (i, j) (with one radius
  // per type, the usual case, those are computed once) and the resistances
  // they give at h_min, which every pair closer than h_min feels
  struct TypePair {
    double hmin, hmax, six_pi_eta, pi_eta, kn, kt, mu, krep;
    double seen_ai = -1.0, seen_aj = -1.0;    // no radius matches before the first pair
    LubContact::ResistanceCoefficients resistance;
    LubContact::Resistance at_hmin;
  };
  std::vector<TypePair> type_pairs;

  double dt;
  class FixNeighHistory *fix_history;
  std::string history_id;    // ID of the history fix

  std::vector<class LubContactObserver *> observers;
  std::vector<class LubContactObserver *> active_observers;    // those that want this pass

  // the force loop (pair_lubcontact_loop.h), for a 3-vector type V
  template <class V> void eval_instance();
  template <class V, int TALLY, int NEWTON_PAIR, int REPULSION> void eval();
  void eval_avx2();    // pair_lubcontact_avx2.cpp, built on x86-64 only
  void eval_avx2_one_pair();
  void eval_avx512();    // pair_lubcontact_avx512.cpp, built on x86-64 only

  // The lane form of the loop (AVX2 and AVX-512 builds, passes that tally
  // nothing, one radius per type): the pairs inside the cut-off are queued
  // by type pair, their rows copied into the queue, then worked on four or
  // eight at a time, one pair per lane of a register, and their results
  // added to the atoms' rows.
  struct LaneQueue {
    static constexpr int CAPACITY = 16;    // pairs; a multiple of 4 and 8
    // per pair, rows of four doubles in lane_storage: x_i - x_j with its
    // squared length, v_i - v_j, a_i w_i + a_j w_j, w_i - w_j, the history;
    // the results take the first rows' places: force and torque on i, torque
    // on j, then the new history and whether the pair touches
    enum Row { DEL = 0, VR, WSUM, DW, U, NROWS, F = DEL, TI = VR, TJ = WSUM };
    double *rows;
    int count;
    double ai, aj, radsum, cutsq;    // of the type pair, whose coefficients are in tp
    TypePair *tp;
    int i[CAPACITY], j[CAPACITY];
    double *history[CAPACITY];
    int *touch[CAPACITY];
    static int offset(int r, int k) { return 4 * (r * CAPACITY + k); }
    double *row(int r, int k) { return rows + offset(r, k); }
  };
  std::vector<LaneQueue> lane_queues;    // one per ordered type pair
  std::vector<double> lane_storage;
  std::vector<double> type_radius;       // the radius of each type's atoms, if all alike
  bool some_repulsion() const;    // some type pair has k_rep > 0
  bool one_radius_per_type();
  // the lane form runs on this pass: it tallies nothing, one radius per type
  bool lanes_apply();
  void prepare_lane_queues();
  template <class L> void eval_lane_form();    // pair_lubcontact_lanes.h
  template <class L, int NEWTON_PAIR> void eval_lanes();
  template <class L, int NEWTON_PAIR> void work_lane_queue(LaneQueue &);
  static bool cpu_has_avx2();
  static bool cpu_has_avx512();
  void allocate();
  void order_neighbours_by_kind();
  // its scratch rows, kept between calls
  std::vector<int> kind_of_neighbour, row_copy_j, row_copy_touch;
  std::vector<double> row_copy_history;
  bigint last_list_build = -1000;    // step of the last rebuild that compute() saw
  void set_coeff(int i, int j, const double *values);
  void check_coefficients(const double *values, const std::string &where);
  std::string read_parameter_file(const char *file, const char *name, double *values);
  std::string scan_parameter_file(const char *file, const char *name, double *values,
                                  int &set_line);
  void estimate_stable_timestep();
  void check_hmax_against_radii();
  void warn_if_no_history();
  const double *find_history(int i, int j) const;
  // stop: as the integration gone unstable, or at run set-up as bad input (input_fix: what to do)
  [[noreturn]] void unstable(const char *what, int i, int j, double h, const char *input_fix);
  [[noreturn]] void overlap_too_large(int i, int j, double h);
  [[noreturn]] void non_finite_force(int i);
};

}    // namespace LAMMPS_NS

#endif
#endif
