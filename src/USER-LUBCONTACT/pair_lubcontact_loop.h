/* -*- c++ -*- ----------------------------------------------------------
   LubContact package: the force loop of pair_style lubcontact.

   Written once against the 3-vector interface of lubcontact_kernels.h and
   compiled for each 3-vector type: LubContact::Vec3 (plain doubles) in
   pair_lubcontact.cpp, LubContact::Vec3Avx2 in pair_lubcontact_avx2.cpp.
   Include it only from those two files.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUBCONTACT_LOOP_H
#define LMP_PAIR_LUBCONTACT_LOOP_H

#include "pair_lubcontact.h"

#include "atom.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"

#include <cmath>

namespace LAMMPS_NS {

// one instance of the loop per combination, so that each carries only the
// branches it needs (the way LAMMPS's OPT styles do it): TALLY for the rare
// passes that tally energy and virial or feed observers, REPULSION when some
// type pair has k_rep > 0
template <class V> void PairLubContact::eval_instance()
{
  const bool tally = evflag || !active_observers.empty();
  const bool repulsion = some_repulsion();
  if (tally) {
    if (force->newton_pair) {
      if (repulsion) eval<V, 1, 1, 1>(); else eval<V, 1, 1, 0>();
    } else {
      if (repulsion) eval<V, 1, 0, 1>(); else eval<V, 1, 0, 0>();
    }
  } else {
    if (force->newton_pair) {
      if (repulsion) eval<V, 0, 1, 1>(); else eval<V, 0, 1, 0>();
    } else {
      if (repulsion) eval<V, 0, 0, 1>(); else eval<V, 0, 0, 0>();
    }
  }
}

template <class V, int TALLY, int NEWTON_PAIR, int REPULSION> void PairLubContact::eval()
{
  using namespace LubContact;

  // no history increments while LAMMPS sets up a run (forces are then
  // recomputed at the same positions)
  const bool update_history = (update->setupflag == 0);
  // per-atom arrays read as flat rows of 3 (LAMMPS allocates them contiguous),
  // which spares a pointer load per array and neighbour
  const double *const x = atom->x[0];
  const double *const v = atom->v[0];
  const double *const omega = atom->omega[0];
  double *const f = atom->f[0];
  double *const torque = atom->torque[0];
  const double *const radius = atom->radius;
  const int *const type = atom->type;
  const int nlocal = atom->nlocal;
  const auto level = static_cast<Lubrication>(lubrication_level);
  const auto form = static_cast<PumpForm>(pump_form);
  const int ntypes1 = atom->ntypes + 1;
  // without lubrication, repulsion or observers only touching pairs have forces
  const bool touching_only = !TALLY && !REPULSION && level == Lubrication::None;

  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double ai = radius[i];
    const V xi = V::load(&x[3 * i]), vi = V::load(&v[3 * i]), wi = V::load(&omega[3 * i]);
    V fi{}, ti{};    // summed, stored once
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *const touch = firsttouch[i];
    double *const allhistory = firsthistory[i];
    TypePair *const type_row = &type_pairs[itype * ntypes1];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int j3 = 3 * j;
      TypePair &tp = type_row[type[j]];
      const double aj = radius[j];
      double *const history = &allhistory[SIZE_HISTORY * jj];

      const V del = xi - V::load(&x[j3]);
      const double rsq = dot(del, del);
      const double radsum = ai + aj;
      const double hcut = touching_only ? 0.0 : tp.hmax;
      if (rsq >= (radsum + hcut) * (radsum + hcut)) {
        touch[jj] = 0;
        history[0] = history[1] = history[2] = 0.0;
        continue;
      }

      const double r = std::sqrt(rsq);
      const double h = r - radsum;
      const bool lubricated = (h > tp.hmin);    // else (every contact) the resistances at h_min
      // the resistances need 1/h: one division gives it and 1/r
      const double r_h_inv = lubricated ? 1.0 / (r * h) : 0.0;
      const double rinv = lubricated ? h * r_h_inv : 1.0 / r;
      const double h_eff = lubricated ? h : tp.hmin;
      const V n = rinv * del;
      const V vr = vi - V::load(&v[j3]);
      const V wj = V::load(&omega[j3]);
      const double vn = dot(vr, n);    // dh/dt
      const V dvt = surface_tangential_velocity(vr, n, wi, wj, ai, aj);

      // lubrication: squeeze along n, shear on the surface velocity, pump torque
      if (ai != tp.seen_ai || aj != tp.seen_aj) {
        tp.resistance = resistance_coefficients(ai, aj, form);
        tp.at_hmin = evaluate_resistance(tp.resistance, tp.hmin, level);
        tp.seen_ai = ai;
        tp.seen_aj = aj;
      }
      Resistance res = tp.at_hmin;
      if (lubricated) res = evaluate_resistance(tp.resistance, h, r * r_h_inv, level);
      const double flub_n = -tp.six_pi_eta * res.squeeze * vn;    // along n
      const V flub_t = (-tp.six_pi_eta * res.shear) * dvt;

      // contact: linear springs, Coulomb cap, history in the tangent plane
      double fc_n = 0.0, evdwl = 0.0;
      V fc_t{};
      if (h < 0.0) {
        const double delta = -h;
        if (delta > overlap_limit * 2.0 * (ai < aj ? ai : aj)) overlap_too_large(i, j, h);
        fc_n = tp.kn * delta;
        touch[jj] = 1;
        V u = V::load(history);
        if (update_history) {
          rotate_history_into_plane(u, n);
          u = u + dt * dvt;
        }
        tangential_contact_force(tp.kt, tp.mu, fc_n, u, fc_t);
        store3(history, u);
        if (TALLY && eflag_either) evdwl = contact_energy(tp.kn, tp.kt, delta, u);
      } else {
        touch[jj] = 0;
        history[0] = history[1] = history[2] = 0.0;
      }

      // repulsion, regularised like the lubrication
      const double frep =
          (REPULSION && tp.krep > 0.0) ? repulsion_force(tp.krep, h_eff) : 0.0;

      const V ftan = flub_t + fc_t;
      const V fpair = (flub_n + fc_n + frep) * n + ftan;

      // torques: lever arm of the tangential forces, plus the pump couple
      const V nxft = cross(n, ftan);
      V pump_torque{};
      if (res.pump > 0.0) {
        const V dw = wi - wj;
        pump_torque = (-tp.pi_eta * res.pump) * (dw - dot(dw, n) * n);
      }

      fi = fi + fpair;
      ti = ti + (pump_torque - ai * nxft);
      if (NEWTON_PAIR || j < nlocal) {
        store3(&f[j3], V::load(&f[j3]) - fpair);
        store3(&torque[j3], V::load(&torque[j3]) - (pump_torque + aj * nxft));
      }

      if (TALLY) {
        double fpair3[3];
        store3(fpair3, fpair);
        double del3[3];
        store3(del3, del);
        if (evflag)
          ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, evdwl, 0.0, fpair3[0], fpair3[1], fpair3[2],
                       del3[0], del3[1], del3[2]);
        if (!active_observers.empty()) {
          LubContactPairRecord record;
          record.i = i;
          record.j = j;
          record.weight = (NEWTON_PAIR || j < nlocal) ? 1.0 : 0.5;
          record.h = h;
          record.vn = vn;
          record.flub_n = flub_n;
          record.fc_n = fc_n;
          record.frep = frep;
          record.contact = (h < 0.0);
          record.below_hmin = (h < tp.hmin);
          store3(record.del, del);
          store3(record.n, n);
          store3(record.dvt, dvt);
          store3(record.flub_t, flub_t);
          store3(record.fc_t, fc_t);
          for (auto observer : active_observers) observer->observe(record);
        }
      }
    }
    // a non-finite force of any of i's pairs makes fi non-finite: checked once per atom
    if (!all_finite(fi)) non_finite_force(i);
    store3(&f[3 * i], V::load(&f[3 * i]) + fi);
    store3(&torque[3 * i], V::load(&torque[3 * i]) + ti);
  }
}

}    // namespace LAMMPS_NS

#endif
