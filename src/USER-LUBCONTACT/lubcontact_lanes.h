/* -*- c++ -*- ----------------------------------------------------------
   LubContact: the pair physics of lubcontact_kernels.h for the pairs in
   the lanes of a register, one pair per lane, written once for any lane
   type L (Lanes4 of lubcontact_lanes_avx2.h, Lanes8 of
   lubcontact_lanes_avx512.h).  L gives +, -, *, /, sqrt, fma(a, b, c) =
   a b + c, fms(a, b, c) = a b - c, comparisons to an L::Mask, select, where,
   any, log_positive and L::all; included only by those two headers, after
   they define them.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_LANES_H
#define LUBCONTACT_LANES_H

#include "lubcontact_kernels.h"

namespace LubContact {
inline namespace LUBCONTACT_ISA {

// a 3-vector of each pair of a register's lanes (L: Lanes4, Lanes8), its
// components in three registers
template <class L> struct Vec3L {
  L x, y, z;
};
template <class L> inline Vec3L<L> operator+(const Vec3L<L> &a, const Vec3L<L> &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class L> inline Vec3L<L> operator-(const Vec3L<L> &a, const Vec3L<L> &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class L> inline Vec3L<L> operator*(L s, const Vec3L<L> &a)
{
  return {s * a.x, s * a.y, s * a.z};
}
template <class L> inline Vec3L<L> operator*(double s, const Vec3L<L> &a)
{
  return L::all(s) * a;
}
template <class L> inline L dot(const Vec3L<L> &a, const Vec3L<L> &b)
{
  return fma(a.z, b.z, fma(a.y, b.y, a.x * b.x));
}
template <class L> inline Vec3L<L> cross(const Vec3L<L> &a, const Vec3L<L> &b)
{
  return {fms(a.y, b.z, a.z * b.y), fms(a.z, b.x, a.x * b.z), fms(a.x, b.y, a.y * b.x)};
}
template <class L> inline Vec3L<L> where(typename L::Mask m, const Vec3L<L> &a)
{
  return {where(m, a.x), where(m, a.y), where(m, a.z)};
}

/* ---- the pair physics of lubcontact_kernels.h, a register's lanes at a time ----
   The same equations as the pair loop's one-pair form (pair_lubcontact_loop.h),
   with its branches on the gap turned into selections between lanes; the
   unit tests hold each lane to those kernels.                              */

// what the pairs of one type pair in a register's lanes bring: x_i - x_j and its squared length,
// v_i - v_j, a_i w_i + a_j w_j, w_i - w_j and the tangential history
template <class L> struct LanePairsOf {
  Vec3L<L> del;
  L rsq;
  Vec3L<L> vr, wsum, dw, history;
};

// the coefficients of their type pair
struct LanePairModel {
  double ai, aj;                      // radii of sphere i and sphere j
  double hmin, six_pi_eta, pi_eta;    // regularisation gap; 6 pi eta, pi eta
  double kn, kt, mu, krep;            // contact springs, friction, repulsion (0: none)
  double overlap_max;                 // deepest overlap allowed
  double dt;                          // timestep, for the history's increment
  bool update_history;                // false while LAMMPS sets up a run
  Lubrication level;
  const ResistanceCoefficients *resistance;    // of the radii ai, aj
  Resistance at_hmin;                          // the resistances at h_min
};

template <class L> struct LanePairResultsOf {
  Vec3L<L> force;         // on i (minus it on j)
  Vec3L<L> torque_i, torque_j;
  Vec3L<L> history;       // the new tangential history (zero where not touching)
  typename L::Mask contact;     // h < 0
  typename L::Mask too_deep;    // overlap beyond overlap_max: the run must stop
  L h;                    // the gap
};

// inlined always: a call would pass its many registers through memory
template <class L>
__attribute__((always_inline)) inline LanePairResultsOf<L> lane_pair_forces(const LanePairsOf<L> &p,
                                                                            const LanePairModel &m)
{
  const L zero = L::all(0.0), one = L::all(1.0);
  const L hmin = L::all(m.hmin);
  LanePairResultsOf<L> out;
  const L r = sqrt(p.rsq);
  const L h = r - L::all(m.ai + m.aj);
  out.h = h;
  const typename L::Mask lubricated = h > hmin;
  // one division gives 1/r and, where lubricated, 1/h
  const L inv = one / select(lubricated, r * h, r);
  const L rinv = select(lubricated, h * inv, inv);
  const L h_inv = r * inv;
  const L h_eff = select(lubricated, h, hmin);
  const Vec3L<L> n = rinv * p.del;
  const L vn = dot(p.vr, n);
  // surface_tangential_velocity()
  const Vec3L<L> dvt = p.vr - vn * n - cross(p.wsum, n);

  // lubrication: evaluate_resistance() where lubricated, else at h_min
  L squeeze = zero, shear = zero, pump = zero;
  if (m.level != Lubrication::None) {
    const ResistanceCoefficients &c = *m.resistance;
    const L l_sum = c.log_p + (-2.0) * log_positive(h_eff);
    const L l1 = 0.5 * (l_sum + L::all(c.l_diff));
    const L l2 = 0.5 * (l_sum - L::all(c.l_diff));
    squeeze = select(lubricated, c.sq * h_inv + c.sq1 * l1 + c.sq2 * l2 + c.sqh * h_eff * l_sum,
                     L::all(m.at_hmin.squeeze));
    if (m.level == Lubrication::Full) {
      shear = select(lubricated, (c.sh + c.shh * h_eff) * l_sum, L::all(m.at_hmin.shear));
      pump = select(lubricated, (c.pu1 + c.pu1h * h_eff) * l1 + (c.pu2 + c.pu2h * h_eff) * l2,
                    L::all(m.at_hmin.pump));
    }
  }
  const L flub_n = (-m.six_pi_eta) * squeeze * vn;
  const Vec3L<L> flub_t = ((-m.six_pi_eta) * shear) * dvt;

  // contact: linear springs, Coulomb cap, history in the tangent plane
  out.contact = zero > h;
  out.too_deep = typename L::Mask{};
  L fc_n = zero;
  Vec3L<L> u{zero, zero, zero}, fc_t{zero, zero, zero};
  if (any(out.contact)) {
    const L delta = -h;
    out.too_deep = out.contact && delta > L::all(m.overlap_max);
    fc_n = where(out.contact, m.kn * delta);
    u = p.history;
    if (m.update_history) {
      // rotate_history_into_plane(), then the increment
      const L before = dot(u, u);
      const L un = dot(u, n);
      u = u - un * n;
      const L x = un * un / select(before > zero, before, one);
      L scale = one + x * (0.5 + 0.375 * x);
      const typename L::Mask exact = x >= L::all(1e-5);
      if (any(exact)) scale = select(exact, select(one > x, sqrt(one / (one - x)), one), scale);
      u = scale * u + m.dt * dvt;
    }
    // tangential_contact_force()
    fc_t = (-m.kt) * u;
    const L ft_sq = dot(fc_t, fc_t);
    const L cap = m.mu * fc_n;
    const typename L::Mask sliding = ft_sq > cap * cap;
    if (any(sliding)) {
      const L scale = select(sliding, cap / sqrt(ft_sq), one);
      fc_t = scale * fc_t;
      u = scale * u;
    }
    u = where(out.contact, u);
    fc_t = where(out.contact, fc_t);
  }
  out.history = u;

  // repulsion_force(), regularised like the lubrication
  L frep = zero;
  if (m.krep > 0.0) frep = L::all(m.krep) / (h_eff * sqrt(sqrt(h_eff)));

  const Vec3L<L> ftan = flub_t + fc_t;
  out.force = (flub_n + fc_n + frep) * n + ftan;
  // torques: lever arm of the tangential forces, plus the pump couple
  const Vec3L<L> nxft = cross(n, ftan);
  Vec3L<L> pump_torque{zero, zero, zero};
  if (m.level == Lubrication::Full)
    pump_torque = where(pump > zero, ((-m.pi_eta) * pump) * (p.dw - dot(p.dw, n) * n));
  out.torque_i = pump_torque - m.ai * nxft;
  out.torque_j = -1.0 * (pump_torque + m.aj * nxft);
  return out;
}

}    // namespace LUBCONTACT_ISA
}    // namespace LubContact

#endif
