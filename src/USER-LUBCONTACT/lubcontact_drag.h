/* -*- c++ -*- ----------------------------------------------------------
   LubContact: Stokes drag of one sphere against an imposed uniform flow,
   as pure functions (fix lubcontact/drag calls them; so do the unit tests).

   The imposed flow is the affine flow of a uniformly deforming periodic
   box, u(x) = G (x - x0) + u0, with G the velocity gradient du_a/dx_b.
   LAMMPS describes the box as the upper-triangular matrix H (h[] in Voigt
   order xx yy zz yz xz xy) and its rate of change Hdot (h_rate[]), so
   G = Hdot H^-1, also upper triangular.  Equations: docs/fix_lubcontact_drag.rst.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_DRAG_H
#define LUBCONTACT_DRAG_H

#include "lubcontact_kernels.h"

namespace LubContact {

struct ImposedFlow {
  double grad[3][3];    // G[a][b] = du_a/dx_b
  double x0[3];         // a point of the flow ...
  double u0[3];         // ... and its velocity there
};

// Index of an upper-triangular 3x3 matrix entry in LAMMPS's Voigt order.
inline int voigt_index(int a, int b)
{
  static const int index[3][3] = {{0, 5, 4}, {-1, 1, 3}, {-1, -1, 2}};
  return index[a][b];
}

// The flow of a box whose matrix has the inverse h_inv and changes at the
// rates h_rate, and whose velocity at the point x0 is u0.
inline ImposedFlow box_flow(const double h_inv[6], const double h_rate[6], const double x0[3],
                            const double u0[3])
{
  ImposedFlow flow;
  for (int a = 0; a < 3; a++) {
    flow.x0[a] = x0[a];
    flow.u0[a] = u0[a];
    for (int b = 0; b < 3; b++) {
      double g = 0.0;
      for (int c = a; c <= b; c++) g += h_rate[voigt_index(a, c)] * h_inv[voigt_index(c, b)];
      flow.grad[a][b] = g;    // (no terms below the diagonal)
    }
  }
  return flow;
}

inline void flow_velocity(const ImposedFlow &flow, const double x[3], double u[3])
{
  const double dx[3] = {x[0] - flow.x0[0], x[1] - flow.x0[1], x[2] - flow.x0[2]};
  for (int a = 0; a < 3; a++)
    u[a] = flow.u0[a] + flow.grad[a][0] * dx[0] + flow.grad[a][1] * dx[1] + flow.grad[a][2] * dx[2];
}

// Half the vorticity: the spin of a torque-free sphere in the flow.
inline void flow_spin(const ImposedFlow &flow, double spin[3])
{
  const double(&g)[3][3] = flow.grad;
  spin[0] = 0.5 * (g[2][1] - g[1][2]);
  spin[1] = 0.5 * (g[0][2] - g[2][0]);
  spin[2] = 0.5 * (g[1][0] - g[0][1]);
}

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
  double force[3], torque[3];
  double power;    // rate of work the drag takes out of the sphere's motion (>= 0)
};

// Drag on a sphere moving with v and spinning with w where the flow moves
// with u and spins with spin; no torque unless rotation.
inline SphereDrag stokes_drag(double eta, double a, const double v[3], const double w[3],
                              const double u[3], const double spin[3], bool rotation)
{
  SphereDrag d;
  const double ct = translational_drag_coefficient(eta, a);
  const double cr = rotation ? rotational_drag_coefficient(eta, a) : 0.0;
  d.power = 0.0;
  for (int k = 0; k < 3; k++) {
    const double dv = v[k] - u[k];
    const double dw = w[k] - spin[k];
    d.force[k] = -ct * dv;
    d.torque[k] = -cr * dw;
    d.power += ct * dv * dv + cr * dw * dw;
  }
  return d;
}

}    // namespace LubContact

#endif
