/* -*- c++ -*- ----------------------------------------------------------
   LubContact: the flow a uniformly deforming periodic box imposes, as pure
   functions (fix lubcontact/drag drags the spheres against it; compute
   lubcontact/stress takes it off the velocities in its kinetic row; the
   unit tests hold it to LAMMPS's own streaming velocity).  No LAMMPS here.

   The imposed flow is the affine flow u(x) = G (x - x0) + u0, with G the
   velocity gradient du_a/dx_b.  LAMMPS describes the box as the
   upper-triangular matrix H (h[] in Voigt order xx yy zz yz xz xy) and its
   rate of change Hdot (h_rate[]), so G = Hdot H^-1, also upper triangular.
   Equations: docs/fix_lubcontact_drag.rst.  The 3-vectors are the pair
   kernels' Vec3.
------------------------------------------------------------------------- */

#ifndef LUBCONTACT_FLOW_H
#define LUBCONTACT_FLOW_H

#include "lubcontact_kernels.h"

#include <cmath>

namespace LubContact {

struct ImposedFlow {
  Vec3 grad[3];    // rows of G: grad[a] = (du_a/dx, du_a/dy, du_a/dz)
  Vec3 x0;         // a point of the flow ...
  Vec3 u0;         // ... and its velocity there
};

// Index of an upper-triangular 3x3 matrix entry in LAMMPS's Voigt order.
inline int voigt_index(int a, int b)
{
  static const int index[3][3] = {{0, 5, 4}, {-1, 1, 3}, {-1, -1, 2}};
  return index[a][b];
}

// The flow of a box whose matrix has the inverse h_inv and changes at the
// rates h_rate, and whose velocity at the point x0 is u0.
inline ImposedFlow box_flow(const double h_inv[6], const double h_rate[6], const Vec3 &x0,
                            const Vec3 &u0)
{
  double g[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      g[a][b] = 0.0;    // (no terms below the diagonal)
      for (int c = a; c <= b; c++) g[a][b] += h_rate[voigt_index(a, c)] * h_inv[voigt_index(c, b)];
    }
  return {{{g[0][0], g[0][1], g[0][2]}, {g[1][0], g[1][1], g[1][2]}, {g[2][0], g[2][1], g[2][2]}},
          x0,
          u0};
}

inline Vec3 flow_velocity(const ImposedFlow &flow, const Vec3 &x)
{
  const Vec3 dx = x - flow.x0;
  return flow.u0 + Vec3{dot(flow.grad[0], dx), dot(flow.grad[1], dx), dot(flow.grad[2], dx)};
}

// Half the vorticity: the spin of a torque-free sphere in the flow.
inline Vec3 flow_spin(const ImposedFlow &flow)
{
  const Vec3 *g = flow.grad;
  return {0.5 * (g[2].y - g[1].z), 0.5 * (g[0].z - g[2].x), 0.5 * (g[1].x - g[0].y)};
}

// The streaming velocity of a deforming box as LAMMPS takes it (fix deform's
// remap v, compute temp/deform): at the box's lower corner boxlo, the
// corner's own rate h_ratelo.
inline ImposedFlow streaming_flow(const double h_inv[6], const double h_rate[6],
                                  const double boxlo[3], const double h_ratelo[3])
{
  return box_flow(h_inv, h_rate, Vec3::load(boxlo), Vec3::load(h_ratelo));
}

// The image of a point r (taken from the box centre) inside the periodic
// cell about that centre: r minus the whole box vectors, along the periodic
// directions, that bring its fractional coordinates H^-1 r into [-1/2, 1/2].
// A point already inside is returned as it is.
inline Vec3 image_in_cell(const double h[6], const double h_inv[6], const int periodic[3],
                          const Vec3 &r)
{
  const double lamda[3] = {h_inv[0] * r.x + h_inv[5] * r.y + h_inv[4] * r.z,
                           h_inv[1] * r.y + h_inv[3] * r.z, h_inv[2] * r.z};
  double n[3];
  for (int k = 0; k < 3; k++) n[k] = periodic[k] ? std::round(lamda[k]) : 0.0;
  if (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0) return r;
  return {r.x - (h[0] * n[0] + h[5] * n[1] + h[4] * n[2]), r.y - (h[1] * n[1] + h[3] * n[2]),
          r.z - h[2] * n[2]};
}

}    // namespace LubContact

#endif
