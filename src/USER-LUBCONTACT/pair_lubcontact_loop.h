/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: the force loops of pair_style lubcontact, both
   around LubContact::pair_forces() of lubcontact_kernels.h:
   - eval_one_pair(): a pair at a time, as doubles; every pass can take it,
     and the passes that tally energy, virial or per-pair results for
     observers, or whose types have atoms of several radii, do;
   - eval_batches(): the pairs inside the cut-off are queued by type pair
     and worked on BATCH_WIDTH at a time, one pair per lane of a Batch, so
     that a pair's long chain of square root, division and logarithm
     overlaps with the others' and the branches on the gap become masks.
   Included only by pair_lubcontact.cpp.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUBCONTACT_LOOP_H
#define LMP_PAIR_LUBCONTACT_LOOP_H

#include "pair_lubcontact.h"

#include "atom.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "neigh_list.h"

#include <cstdint>

namespace LAMMPS_NS {

// What both loops read of LAMMPS: the per-atom arrays as flat rows of 3
// (LAMMPS allocates them contiguous, which spares a pointer load per array
// and neighbour), and the neighbour list with its touch flags and histories.
struct PairLoopData {
  const double *x, *v, *omega, *radius;
  double *f, *torque;
  const int *type;
  int nlocal, ntypes1;
  int inum;
  const int *ilist, *numneigh;
  int **firstneigh, **firsttouch;
  double **firsthistory;
  PairLoopData(Atom *atom, NeighList *list, FixNeighHistory *history) :
      x(atom->x[0]), v(atom->v[0]), omega(atom->omega[0]), radius(atom->radius), f(atom->f[0]),
      torque(atom->torque[0]), type(atom->type), nlocal(atom->nlocal), ntypes1(atom->ntypes + 1),
      inum(list->inum), ilist(list->ilist), numneigh(list->numneigh), firstneigh(list->firstneigh),
      firsttouch(history->firstflag), firsthistory(history->firstvalue)
  {
  }
};

template <int TALLY, int NEWTON_PAIR> void PairLubContact::eval_one_pair()
{
  using namespace LubContact;
  const PairStep step = pass_settings();
  const PairLoopData d(atom, list, fix_history);
  const double *const x = d.x, *const v = d.v, *const omega = d.omega;
  double *const f = d.f, *const torque = d.torque;
  const int nlocal = d.nlocal;
  // without lubrication, repulsion or observers only touching pairs have forces
  const bool touching_only = !TALLY && !some_repulsion() && step.level == Lubrication::None;

  for (int ii = 0; ii < d.inum; ii++) {
    const int i = d.ilist[ii];
    const double ai = d.radius[i];
    const Vec3 xi = Vec3::load(&x[3 * i]), vi = Vec3::load(&v[3 * i]),
               wi = Vec3::load(&omega[3 * i]);
    Vec3 fi{0.0, 0.0, 0.0}, ti{0.0, 0.0, 0.0};    // summed, stored once
    const int *const jlist = d.firstneigh[i];
    const int jnum = d.numneigh[i];
    int *const touch = d.firsttouch[i];
    double *const allhistory = d.firsthistory[i];
    PairModel *const model_row = &models[d.type[i] * d.ntypes1];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int j3 = 3 * j;
      PairModel &model = model_row[d.type[j]];
      const double aj = d.radius[j];
      double *const history = &allhistory[SIZE_HISTORY * jj];

      PairState<double> pair;
      pair.del = xi - Vec3::load(&x[j3]);
      pair.rsq = dot(pair.del, pair.del);
      const double cut = touching_only ? ai + aj
                                       : pair_cutoff(model.coeff.hmax, ai, aj, step.gap_scale);
      if (pair.rsq >= cut * cut) {
        touch[jj] = 0;
        history[0] = history[1] = history[2] = 0.0;
        continue;
      }
      set_radii(model, ai, aj, step);
      const Vec3 wj = Vec3::load(&omega[j3]);
      pair.vr = vi - Vec3::load(&v[j3]);
      pair.wsum = ai * wi + aj * wj;
      pair.dw = wi - wj;
      pair.history = Vec3::load(history);
      const PairResult<double> out = pair_forces(pair, model, step);

      if (out.too_deep) overlap_too_large(i, j, out.h);
      touch[jj] = out.contact;
      store3(history, out.history);
      fi = fi + out.force;
      ti = ti + out.torque_i;
      if (NEWTON_PAIR || j < nlocal) {
        store3(&f[j3], Vec3::load(&f[j3]) - out.force);
        store3(&torque[j3], Vec3::load(&torque[j3]) + out.torque_j);
      }

      if (TALLY) {
        const double evdwl = (eflag_either && out.contact)
            ? contact_energy(model.coeff.kn, model.coeff.kt, -out.h, out.history)
            : 0.0;
        if (evflag)
          ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, evdwl, 0.0, out.force.x, out.force.y, out.force.z,
                       pair.del.x, pair.del.y, pair.del.z);
        if (!active_observers.empty()) {
          LubContactPairRecord record;
          record.i = i;
          record.j = j;
          record.weight = (NEWTON_PAIR || j < nlocal) ? 1.0 : 0.5;
          record.h = out.h;
          record.vn = out.vn;
          record.flub_n = out.flub_n;
          record.fc_n = out.fc_n;
          record.frep = out.frep;
          record.contact = out.contact;
          record.below_hmin = (out.h < model.hmin);
          store3(record.del, pair.del);
          store3(record.n, out.n);
          store3(record.dvt, out.dvt);
          store3(record.flub_t, out.flub_t);
          store3(record.fc_t, out.fc_t);
          for (auto observer : active_observers) observer->observe(record);
        }
      }
    }
    // a non-finite force of any of i's pairs makes fi non-finite: checked once per atom
    if (!all_finite(fi)) non_finite_force(i);
    store3(&f[3 * i], Vec3::load(&f[3 * i]) + fi);
    store3(&torque[3 * i], Vec3::load(&torque[3 * i]) + ti);
  }
}

#if LUBCONTACT_BATCH_WIDTH > 0

/* The batch loop's queues, one per ordered type pair: per pair, columns of
   the numbers of PairState (x_i - x_j, |x_i - x_j|^2, v_i - v_j,
   a_i w_i + a_j w_j, w_i - w_j, history), which the results then take the
   places of (force, torque on i, torque on j, history, touching).        */
struct PairLubContact::BatchQueues {
  static constexpr int CAPACITY = 16;    // pairs; a multiple of every BATCH_WIDTH
  enum Column { DX, DY, DZ, RSQ, VX, VY, VZ, SX, SY, SZ, WX, WY, WZ, UX, UY, UZ, NCOLUMNS };
  enum Result {
    FX = DX,
    FY = DY,
    FZ = DZ,
    TIX = VX,
    TIY = VY,
    TIZ = VZ,
    TJX = SX,
    TJY = SY,
    TJZ = SZ,
    TOUCH = WX
  };
  struct Queue {
    double *columns;    // NCOLUMNS of CAPACITY each
    int count;
    double cutsq;    // of the type pair, whose model is *model
    LubContact::PairModel *model;
    int i[CAPACITY], j[CAPACITY];
    double *history[CAPACITY];
    int *touch[CAPACITY];
    double *column(int c) { return columns + c * CAPACITY; }
  };
  std::vector<Queue> queues;
  std::vector<double> storage;
  std::vector<double> type_radius;    // the radius of each type's atoms (-1: none here)
};

template <int NEWTON_PAIR> void PairLubContact::eval_batches()
{
  using namespace LubContact;
  typedef BatchQueues Q;
  const PairStep step = pass_settings();
  const PairLoopData d(atom, list, fix_history);
  const int ntypes1 = d.ntypes1;
  const int nqueues = ntypes1 * ntypes1;
  BatchQueues &b = *batches;
  if (static_cast<int>(b.queues.size()) != nqueues) {
    constexpr int QUEUE_DOUBLES = Q::NCOLUMNS * Q::CAPACITY;
    b.queues.assign(nqueues, Q::Queue());
    b.storage.assign(static_cast<size_t>(nqueues) * QUEUE_DOUBLES + 8, 0.0);
    // columns 64-byte aligned, so that a batch never straddles cache lines
    const auto address = reinterpret_cast<std::uintptr_t>(b.storage.data());
    double *base = b.storage.data() + ((64 - address % 64) % 64) / sizeof(double);
    for (int q = 0; q < nqueues; q++) b.queues[q].columns = base + q * QUEUE_DOUBLES;
  }
  // as in the one-pair loop: without lubrication or repulsion only touching pairs have forces
  const bool touching_only = !some_repulsion() && step.level == Lubrication::None;
  for (int it = 1; it < ntypes1; it++)
    for (int jt = 1; jt < ntypes1; jt++) {
      Q::Queue &q = b.queues[it * ntypes1 + jt];
      PairModel &model = models[it * ntypes1 + jt];
      q.count = 0;
      q.model = &model;
      const double ai = b.type_radius[it], aj = b.type_radius[jt];
      if (ai < 0.0 || aj < 0.0) {    // a type without atoms here: no pairs
        q.cutsq = -1.0;
        continue;
      }
      set_radii(model, ai, aj, step);
      const double cut = ai + aj + (touching_only ? 0.0 : model.hmax);
      q.cutsq = cut * cut;
    }

  double *const f = d.f, *const torque = d.torque;
  const int nlocal = d.nlocal;
  // the pairs of a queue, BATCH_WIDTH at a time, and their results added to the atoms' rows
  auto work = [&](Q::Queue &q) {
    const int npairs = q.count;
    q.count = 0;
    const PairModel &model = *q.model;
    for (int first = 0; first < npairs; first += BATCH_WIDTH) {
      auto column = [&](int c) {
        return load_batch(q.column(c) + first);
      };
      auto vec3 = [&](int c) {
        return Vec3Of<Batch>{column(c), column(c + 1), column(c + 2)};
      };
      PairState<Batch> pair;
      pair.del = vec3(Q::DX);
      pair.rsq = column(Q::RSQ);
      pair.vr = vec3(Q::VX);
      pair.wsum = vec3(Q::SX);
      pair.dw = vec3(Q::WX);
      pair.history = vec3(Q::UX);
      const PairResult<Batch> out = pair_forces(pair, model, step);

      // the lanes past the last pair hold what earlier pairs left there
      const int lanes = (npairs - first < BATCH_WIDTH) ? npairs - first : BATCH_WIDTH;
      const int valid = (1 << lanes) - 1;
      if (lanes_of(out.too_deep) & valid) {
        const int lane = __builtin_ctz(lanes_of(out.too_deep) & valid);
        overlap_too_large(q.i[first + lane], q.j[first + lane], out.h[lane]);
      }
      const Batch sum = out.force.x + out.force.y + out.force.z + out.torque_i.x + out.torque_i.y +
          out.torque_i.z + out.torque_j.x + out.torque_j.y + out.torque_j.z;
      if (lanes_of(non_finite(sum)) & valid)
        non_finite_force(q.i[first + __builtin_ctz(lanes_of(non_finite(sum)) & valid)]);

      auto put = [&](int c, const Vec3Of<Batch> &a) {
        store_batch(q.column(c) + first, a.x);
        store_batch(q.column(c + 1) + first, a.y);
        store_batch(q.column(c + 2) + first, a.z);
      };
      put(Q::FX, out.force);
      put(Q::TIX, out.torque_i);
      put(Q::TJX, out.torque_j);
      put(Q::UX, out.history);
      store_batch(q.column(Q::TOUCH) + first, where(out.contact, all<Batch>(1.0)));
      for (int k = first; k < first + lanes; k++) {
        auto result = [&](int c) {
          return Vec3{q.column(c)[k], q.column(c + 1)[k], q.column(c + 2)[k]};
        };
        const int i = q.i[k], j = q.j[k];
        const Vec3 force = result(Q::FX);
        store3(&f[3 * i], Vec3::load(&f[3 * i]) + force);
        store3(&torque[3 * i], Vec3::load(&torque[3 * i]) + result(Q::TIX));
        if (NEWTON_PAIR || j < nlocal) {
          store3(&f[3 * j], Vec3::load(&f[3 * j]) - force);
          store3(&torque[3 * j], Vec3::load(&torque[3 * j]) + result(Q::TJX));
        }
        store3(q.history[k], result(Q::UX));
        *q.touch[k] = (q.column(Q::TOUCH)[k] != 0.0);
      }
    }
  };

  const double *const x = d.x, *const v = d.v, *const omega = d.omega;
  const int *const type = d.type;
  for (int ii = 0; ii < d.inum; ii++) {
    const int i = d.ilist[ii];
    const Vec3 xi = Vec3::load(&x[3 * i]), vi = Vec3::load(&v[3 * i]),
               wi = Vec3::load(&omega[3 * i]);
    const Vec3 awi = b.type_radius[type[i]] * wi;
    const int *const jlist = d.firstneigh[i];
    const int jnum = d.numneigh[i];
    int *const touch = d.firsttouch[i];
    double *const allhistory = d.firsthistory[i];
    Q::Queue *const queue_row = &b.queues[type[i] * ntypes1];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      Q::Queue &q = queue_row[type[j]];
      double *const history = &allhistory[SIZE_HISTORY * jj];
      const Vec3 del = xi - Vec3::load(&x[3 * j]);
      const double rsq = dot(del, del);
      // (a NaN distance is queued, as in the one-pair loop, so that its force stops the run)
      if (rsq >= q.cutsq) {
        touch[jj] = 0;
        history[0] = history[1] = history[2] = 0.0;
        continue;
      }
      const int k = q.count++;
      const Vec3 wj = Vec3::load(&omega[3 * j]);
      auto put = [&](int c, const Vec3 &a) {
        q.column(c)[k] = a.x;
        q.column(c + 1)[k] = a.y;
        q.column(c + 2)[k] = a.z;
      };
      put(Q::DX, del);
      q.column(Q::RSQ)[k] = rsq;
      put(Q::VX, vi - Vec3::load(&v[3 * j]));
      put(Q::SX, awi + b.type_radius[type[j]] * wj);
      put(Q::WX, wi - wj);
      put(Q::UX, Vec3::load(history));
      q.i[k] = i;
      q.j[k] = j;
      q.history[k] = history;
      q.touch[k] = &touch[jj];
      if (q.count == Q::CAPACITY) work(q);
    }
  }
  for (Q::Queue &q : b.queues)
    if (q.count > 0) work(q);
}

#else

struct PairLubContact::BatchQueues {};    // (a build without vector types has no batch loop)

#endif

}    // namespace LAMMPS_NS

#endif
