/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: the lane form of pair_style lubcontact's force loop,
   written once for a lane type L (Lanes4: pair_lubcontact_avx2.cpp,
   Lanes8: pair_lubcontact_avx512.cpp).  Include it only from those files,
   after the lane header of their instruction set.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUBCONTACT_LANES_H
#define LMP_PAIR_LUBCONTACT_LANES_H

#include "pair_lubcontact.h"

#include "atom.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"

#include <cmath>

namespace LAMMPS_NS {

/* ----------------------------------------------------------------------
   The lane form.  Walking the neighbour lists, each pair's rows (x_i - x_j,
   v_i - v_j, omega, history) are written into its type pair's queue
   without a branch: every neighbour is written, and the queue's count
   moves on only for those inside the cut-off.  A full queue (and at the
   end every queue) is worked on L::WIDTH pairs at a time, and the results
   of each register's pairs are added to the atoms' rows pair by pair.
------------------------------------------------------------------------- */

// the lane form where it applies (see lanes_apply), else the AVX2 one-pair loop
template <class L> void PairLubContact::eval_lane_form()
{
  if (!lanes_apply()) {
    eval_avx2_one_pair();
    return;
  }
  if (force->newton_pair)
    eval_lanes<L, 1>();
  else
    eval_lanes<L, 0>();
}

template <class L, int NEWTON_PAIR> void PairLubContact::eval_lanes()
{
  using namespace LubContact;
  const int ntypes1 = atom->ntypes + 1;
  prepare_lane_queues();

  using V = Vec3Avx2;
  const double *const x = atom->x[0];
  const double *const v = atom->v[0];
  const double *const omega = atom->omega[0];
  const int *const type = atom->type;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;
  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const V xi = V::load(&x[3 * i]), vi = V::load(&v[3 * i]), wi = V::load(&omega[3 * i]);
    const V awi = type_radius[type[i]] * wi;
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *const touch = firsttouch[i];
    double *const allhistory = firsthistory[i];
    LaneQueue *const queue_row = &lane_queues[type[i] * ntypes1];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      LaneQueue &q = queue_row[type[j]];
      // read before anything is written, so that nothing is read twice
      const int k = q.count;
      double *const rows = q.rows;
      const double aj = q.aj, cutsq = q.cutsq;
      double *const history = &allhistory[SIZE_HISTORY * jj];
      const V del = xi - V::load(&x[3 * j]);
      const V wj = V::load(&omega[3 * j]);
      const double rsq = dot(del, del);
      auto put = [&](int row, const V &a) { _mm256_store_pd(rows + LaneQueue::offset(row, k), a.v); };
      // the fourth lane of the row of x_i - x_j carries rsq
      put(LaneQueue::DEL, V{_mm256_blend_pd(del.v, _mm256_set1_pd(rsq), 8)});
      put(LaneQueue::VR, vi - V::load(&v[3 * j]));
      put(LaneQueue::WSUM, awi + aj * wj);
      put(LaneQueue::DW, wi - wj);
      put(LaneQueue::U, V::load(history));
      // written back after the lanes for the pairs inside the cut-off
      store3(history, V{_mm256_setzero_pd()});
      touch[jj] = 0;
      q.i[k] = i;
      q.j[k] = j;
      q.history[k] = history;
      q.touch[k] = &touch[jj];
      // (a NaN distance is queued, as in the one-pair loop, so that its force stops the run)
      q.count = k + !(rsq >= cutsq);
      if (q.count == LaneQueue::CAPACITY) work_lane_queue<L, NEWTON_PAIR>(q);
    }
  }
  for (LaneQueue &q : lane_queues)
    if (q.count > 0) work_lane_queue<L, NEWTON_PAIR>(q);
}

template <class L, int NEWTON_PAIR> void PairLubContact::work_lane_queue(LaneQueue &q)
{
  using namespace LubContact;
  const int npairs = q.count;
  q.count = 0;
  constexpr int WIDTH = L::WIDTH;
  const int nblocks = (npairs + WIDTH - 1) / WIDTH;
  // the last block's spare lanes repeat the last pair (their results unused)
  for (int k = npairs; k < WIDTH * nblocks; k++) {
    for (int r = 0; r <= LaneQueue::U; r++)
      for (int d = 0; d < 4; d++) q.row(r, k)[d] = q.row(r, npairs - 1)[d];
  }

  const TypePair &tp = *q.tp;
  LanePairModel model;
  model.ai = q.ai;
  model.aj = q.aj;
  model.hmin = tp.hmin;
  model.six_pi_eta = tp.six_pi_eta;
  model.pi_eta = tp.pi_eta;
  model.kn = tp.kn;
  model.kt = tp.kt;
  model.mu = tp.mu;
  model.krep = tp.krep;
  model.overlap_max = overlap_limit * 2.0 * (q.ai < q.aj ? q.ai : q.aj);
  model.dt = dt;
  model.update_history = (update->setupflag == 0);
  model.level = static_cast<Lubrication>(lubrication_level);
  model.resistance = &tp.resistance;
  model.at_hmin = tp.at_hmin;

  using V = Vec3Avx2;
  double *const f = atom->f[0];
  double *const torque = atom->torque[0];
  const int nlocal = atom->nlocal;
  double *const rows = q.rows;

  for (int b = 0; b < WIDTH * nblocks; b += WIDTH) {
    // (the null fourth-lane pointer picks the transpose for L)
    auto lanes_of_rows = [&](int row, L *w) { return rows_to_lanes(rows + LaneQueue::offset(row, b), w); };
    LanePairsOf<L> pairs;
    pairs.del = lanes_of_rows(LaneQueue::DEL, &pairs.rsq);
    pairs.vr = lanes_of_rows(LaneQueue::VR, nullptr);
    pairs.wsum = lanes_of_rows(LaneQueue::WSUM, nullptr);
    pairs.dw = lanes_of_rows(LaneQueue::DW, nullptr);
    pairs.history = lanes_of_rows(LaneQueue::U, nullptr);
    const LanePairResultsOf<L> out = lane_pair_forces(pairs, model);
    if (any(out.too_deep)) {
      const int lane = __builtin_ctz(lanes_of(out.too_deep));
      alignas(64) double h[WIDTH];
      out.h.store(h);
      overlap_too_large(q.i[b + lane], q.j[b + lane], h[lane]);
    }
    const Vec3L<L> &fpair = out.force, &torque_i = out.torque_i, &torque_j = out.torque_j;
    lanes_to_rows(fpair, rows + LaneQueue::offset(LaneQueue::F, b));
    lanes_to_rows(torque_i, rows + LaneQueue::offset(LaneQueue::TI, b));
    lanes_to_rows(torque_j, rows + LaneQueue::offset(LaneQueue::TJ, b));
    // the fourth lane of the history's row: 1 where touching
    lanes_to_rows(out.history, rows + LaneQueue::offset(LaneQueue::U, b),
                  where(out.contact, L::all(1.0)));
    const int lanes = (npairs - b < WIDTH) ? npairs - b : WIDTH;    // spare lanes repeat a real pair
    const L sum = fpair.x + fpair.y + fpair.z + torque_i.x + torque_i.y + torque_i.z +
        torque_j.x + torque_j.y + torque_j.z;
    if (any(non_finite(sum))) {
      alignas(64) double sums[WIDTH];
      sum.store(sums);
      for (int lane = 0; lane < lanes; lane++)
        if (!std::isfinite(sums[lane])) non_finite_force(q.i[b + lane]);
    }

    // the results added to the atoms' rows, pair by pair
    for (int k = b; k < b + lanes; k++) {
      const int i = q.i[k], j = q.j[k];
      auto result = [&](int row) { return V{_mm256_load_pd(rows + LaneQueue::offset(row, k))}; };
      const V f_pair = result(LaneQueue::F), t_i = result(LaneQueue::TI),
              t_j = result(LaneQueue::TJ), u_new = result(LaneQueue::U);
      double *const history = q.history[k];
      int *const touch = q.touch[k];
      store3(&f[3 * i], V::load(&f[3 * i]) + f_pair);
      store3(&torque[3 * i], V::load(&torque[3 * i]) + t_i);
      if (NEWTON_PAIR || j < nlocal) {
        store3(&f[3 * j], V::load(&f[3 * j]) - f_pair);
        store3(&torque[3 * j], V::load(&torque[3 * j]) + t_j);
      }
      store3(history, u_new);
      *touch = (rows[LaneQueue::offset(LaneQueue::U, k) + 3] != 0.0);
    }
  }
}

}    // namespace LAMMPS_NS

#endif
