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

}    // namespace LubContact

#endif
