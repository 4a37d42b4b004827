/* -*- c++ -*- ----------------------------------------------------------
   LubContact: Stokes drag of one sphere against the imposed flow of the
   box (lubcontact_flow.h), as pure functions (fix lubcontact/drag calls
   them; so do the unit tests).  Equations: docs/fix_lubcontact_drag.rst.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_DRAG_H
#define LUBCONTACT_DRAG_H

#include "lubcontact_flow.h"
#include "lubcontact_kernels.h"

namespace LubContact {

// Stokes resistances of a sphere of radius a in a fluid of viscosity eta.
inline double translational_drag_coefficient(double eta, double a)
{
  return 6.0 * PI * eta * a;
}

inline double rotational_drag_coefficient(double eta, double a)
{
  return 8.0 * PI * eta * a * a * a;
}

struct SphereDrag {
  Vec3 force, torque;
};

// Drag on a sphere moving with v and spinning with w where the flow moves
// with u and spins with spin; no torque unless rotation.
inline SphereDrag stokes_drag(double eta, double a, const Vec3 &v, const Vec3 &w, const Vec3 &u,
                              const Vec3 &spin, bool rotation)
{
  const double cr = rotation ? rotational_drag_coefficient(eta, a) : 0.0;
  return {-translational_drag_coefficient(eta, a) * (v - u), -cr * (w - spin)};
}

// The rate of work a drag takes out of the sphere's motion relative to the
// flow (>= 0), from the drag itself: with F = -c_t (v - u),
// -F.(v - u) = |F|^2 / c_t, and likewise for the torque.
inline double drag_power(double eta, double a, const SphereDrag &d)
{
  if (a <= 0.0 || eta <= 0.0) return 0.0;    // no drag on a point
  return dot(d.force, d.force) / translational_drag_coefficient(eta, a) +
      dot(d.torque, d.torque) / rotational_drag_coefficient(eta, a);
}

// The drag's virial, in LAMMPS's Voigt order xx yy zz xy xz yz as the
// force-applying fixes tally it (xy = F_x r_y, xz = F_x r_z, yz = F_y r_z),
// for a force f acting at r from the reference point.  These are the
// components that pair with the box's upper-triangular velocity gradient G:
// sum_k G_k w_k = f . (G r), the drag's power at the flow's velocity there.
inline void drag_virial(const Vec3 &f, const Vec3 &r, double w[6])
{
  w[0] = f.x * r.x;
  w[1] = f.y * r.y;
  w[2] = f.z * r.z;
  w[3] = f.x * r.y;
  w[4] = f.x * r.z;
  w[5] = f.y * r.z;
}

}    // namespace LubContact

#endif
