// Unit tests of the drag physics in lubcontact_drag.h and of the imposed flow
// of a deforming box in lubcontact_flow.h (with its spin, and as LAMMPS's
// streaming velocity), and the Stokes drag of one sphere.

#include "lubcontact_drag.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace LubContact;

namespace {

// Voigt order xx yy zz yz xz xy; the inverse of an upper-triangular box
// matrix written out by hand.
void box_inverse(const double h[6], double h_inv[6])
{
  h_inv[0] = 1.0 / h[0];
  h_inv[1] = 1.0 / h[1];
  h_inv[2] = 1.0 / h[2];
  h_inv[3] = -h[3] / (h[1] * h[2]);
  h_inv[4] = (h[3] * h[5] - h[1] * h[4]) / (h[0] * h[1] * h[2]);
  h_inv[5] = -h[5] / (h[0] * h[1]);
}

const Vec3 ORIGIN{0.0, 0.0, 0.0};
const Vec3 AT_REST{0.0, 0.0, 0.0};

double component(const Vec3 &a, int k)
{
  return k == 0 ? a.x : (k == 1 ? a.y : a.z);
}

// G[a][b] of a flow
double gradient(const ImposedFlow &flow, int a, int b)
{
  return component(flow.grad[a], b);
}

}    // namespace

// LAMMPS's streaming velocity of a point x of a deforming box, written as
// compute temp/deform writes it: in the box's fractional coordinates
// lamda = H^-1 (x - boxlo), Hdot lamda + h_ratelo.
TEST(StreamingFlow, IsLammpsStreamingVelocityInFractionalCoordinates)
{
  const double h[6] = {5.0, 7.0, 6.0, -1.2, 0.8, 2.5};
  const double h_rate[6] = {0.01, -0.02, 0.03, 0.4, -0.25, 0.7};
  const double boxlo[3] = {-2.0, 1.0, 0.5};
  const double h_ratelo[3] = {-0.3, 0.2, 0.1};
  double h_inv[6];
  box_inverse(h, h_inv);
  const ImposedFlow flow = streaming_flow(h_inv, h_rate, boxlo, h_ratelo);
  for (const Vec3 &x : {Vec3{0.0, 0.0, 0.0}, Vec3{4.0, 3.0, -1.0}, Vec3{-6.5, 9.0, 12.0}}) {
    const double d[3] = {x.x - boxlo[0], x.y - boxlo[1], x.z - boxlo[2]};
    const double lamda[3] = {h_inv[0] * d[0] + h_inv[5] * d[1] + h_inv[4] * d[2],
                             h_inv[1] * d[1] + h_inv[3] * d[2], h_inv[2] * d[2]};
    const double stream[3] = {h_rate[0] * lamda[0] + h_rate[5] * lamda[1] + h_rate[4] * lamda[2] +
                                  h_ratelo[0],
                              h_rate[1] * lamda[1] + h_rate[3] * lamda[2] + h_ratelo[1],
                              h_rate[2] * lamda[2] + h_ratelo[2]};
    const Vec3 u = flow_velocity(flow, x);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(component(u, k), stream[k], 1e-14) << k;
  }
  // at the lower corner, the corner's own rate
  const Vec3 at_lo = flow_velocity(flow, Vec3::load(boxlo));
  for (int k = 0; k < 3; k++) EXPECT_EQ(component(at_lo, k), h_ratelo[k]);
}

TEST(BoxFlow, SimpleShearOfATiltedBox)
{
  // xy tilt changing at gdot L_y: u_x = gdot y whatever the tilt already is
  const double gdot = 0.3, Ly = 7.0;
  const double h[6] = {5.0, Ly, 6.0, 0.0, 0.0, 2.5};
  double h_inv[6];
  box_inverse(h, h_inv);
  const double h_rate[6] = {0.0, 0.0, 0.0, 0.0, 0.0, gdot * Ly};
  const ImposedFlow flow = box_flow(h_inv, h_rate, ORIGIN, AT_REST);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      EXPECT_NEAR(gradient(flow, a, b), (a == 0 && b == 1) ? gdot : 0.0, 1e-15) << a << b;
  const Vec3 u = flow_velocity(flow, Vec3{4.0, 3.0, -1.0});
  EXPECT_NEAR(u.x, gdot * 3.0, 1e-15);
  EXPECT_EQ(u.y, 0.0);
  EXPECT_EQ(u.z, 0.0);
  const Vec3 spin = flow_spin(flow);
  EXPECT_EQ(spin.x, 0.0);
  EXPECT_EQ(spin.y, 0.0);
  EXPECT_NEAR(spin.z, -0.5 * gdot, 1e-15);
}

TEST(BoxFlow, EveryShearPlaneAndSign)
{
  // (tilt index, velocity component, gradient direction, spin component, spin sign)
  struct Case {
    int voigt, a, b, spin_k;
    double spin_sign;
  };
  const Case cases[3] = {{5, 0, 1, 2, -1.0}, {4, 0, 2, 1, +1.0}, {3, 1, 2, 0, -1.0}};
  const double h[6] = {5.0, 6.0, 7.0, 0.0, 0.0, 0.0};
  double h_inv[6];
  box_inverse(h, h_inv);
  const double edge[3] = {h[0], h[1], h[2]};
  for (const Case &c : cases)
    for (double gdot : {0.2, -0.7}) {
      double h_rate[6] = {0, 0, 0, 0, 0, 0};
      h_rate[c.voigt] = gdot * edge[c.b];
      const ImposedFlow flow = box_flow(h_inv, h_rate, ORIGIN, AT_REST);
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          EXPECT_NEAR(gradient(flow, a, b), (a == c.a && b == c.b) ? gdot : 0.0, 1e-15)
              << "tilt " << c.voigt << " entry " << a << b;
      const Vec3 spin = flow_spin(flow);
      for (int k = 0; k < 3; k++)
        EXPECT_NEAR(component(spin, k), (k == c.spin_k) ? c.spin_sign * 0.5 * gdot : 0.0, 1e-15);
    }
}

TEST(BoxFlow, UniformExtensionAboutAPoint)
{
  // each edge growing at rate e_k L_k: u_k = e_k (x_k - x0_k) + u0_k, no spin
  const double h[6] = {4.0, 5.0, 6.0, 0.0, 0.0, 0.0};
  double h_inv[6];
  box_inverse(h, h_inv);
  const double e[3] = {0.1, -0.05, -0.05};
  const double h_rate[6] = {e[0] * h[0], e[1] * h[1], e[2] * h[2], 0.0, 0.0, 0.0};
  const Vec3 x0{1.0, 2.0, 3.0}, u0{0.5, 0.0, -0.25}, x{3.0, -1.0, 4.0};
  const ImposedFlow flow = box_flow(h_inv, h_rate, x0, u0);
  const Vec3 u = flow_velocity(flow, x), spin = flow_spin(flow);
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(component(u, k), e[k] * (component(x, k) - component(x0, k)) + component(u0, k),
                1e-15);
    EXPECT_EQ(component(spin, k), 0.0);
  }
}

TEST(BoxFlow, ImagesDifferByTheRateOfTheBoxVectors)
{
  // what remap v adds to an atom crossing a boundary: the rate of that box vector
  const double h[6] = {5.0, 6.0, 7.0, 1.0, -2.0, 0.5};
  double h_inv[6];
  box_inverse(h, h_inv);
  const double h_rate[6] = {0.01, 0.02, -0.03, 0.4, -0.5, 0.6};
  const ImposedFlow flow = box_flow(h_inv, h_rate, ORIGIN, AT_REST);
  const Vec3 x{1.0, 2.0, 3.0};
  // box vectors b (columns of H) and their rates
  const Vec3 b[3] = {{h[0], 0, 0}, {h[5], h[1], 0}, {h[4], h[3], h[2]}};
  const Vec3 bdot[3] = {
      {h_rate[0], 0, 0}, {h_rate[5], h_rate[1], 0}, {h_rate[4], h_rate[3], h_rate[2]}};
  const Vec3 u = flow_velocity(flow, x);
  for (int v = 0; v < 3; v++) {
    const Vec3 difference = flow_velocity(flow, x + b[v]) - u;
    for (int k = 0; k < 3; k++)
      EXPECT_NEAR(component(difference, k), component(bdot[v], k), 1e-14) << v << k;
  }
}

TEST(StokesDrag, ForceTorqueAndPower)
{
  const double eta = 0.1, a = 0.7;
  const Vec3 v{1.0, -2.0, 0.5}, w{0.3, 0.0, -1.0}, u{0.5, 0.0, 0.0}, spin{0.0, 0.0, -0.25};
  const SphereDrag d = stokes_drag(eta, a, v, w, u, spin, true);
  const double ct = 6.0 * M_PI * eta * a, cr = 8.0 * M_PI * eta * a * a * a;
  double power = 0.0;
  for (int k = 0; k < 3; k++) {
    const double dv = component(v, k) - component(u, k);
    const double dw = component(w, k) - component(spin, k);
    EXPECT_NEAR(component(d.force, k), -ct * dv, 1e-15);
    EXPECT_NEAR(component(d.torque, k), -cr * dw, 1e-15);
    power -= component(d.force, k) * dv + component(d.torque, k) * dw;
  }
  EXPECT_NEAR(drag_power(eta, a, d), power, 1e-14);
  EXPECT_GT(power, 0.0);

  const SphereDrag no_rotation = stokes_drag(eta, a, v, w, u, spin, false);
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(component(no_rotation.force, k), component(d.force, k));
    EXPECT_EQ(component(no_rotation.torque, k), 0.0);
  }
}

TEST(StokesDrag, NothingOnASphereThatMovesWithTheFlow)
{
  const Vec3 v{0.4, -0.1, 0.2}, w{0.0, 0.1, -0.3};
  const SphereDrag d = stokes_drag(0.1, 0.5, v, w, v, w, true);
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(component(d.force, k), 0.0);
    EXPECT_EQ(component(d.torque, k), 0.0);
  }
  EXPECT_EQ(drag_power(0.1, 0.5, d), 0.0);
}

TEST(StokesDrag, ExplicitDecayIsStableBelowTheCriticalTimestep)
{
  // LAMMPS's velocity Verlet with the drag taken from the half-step velocity:
  // v <- v + dt/2 f/m; f = -c v; v <- v + dt/2 f/m
  const double m = 0.5, c = translational_drag_coefficient(0.1, 0.5);
  const double dt_c = critical_timestep(m, 0.0, c);
  EXPECT_NEAR(dt_c, 2.0 * m / c, 1e-15);
  auto final_speed = [&](double dt) {
    double v = 1.0, f = -c * v;
    for (int step = 0; step < 400; step++) {
      v += 0.5 * dt * f / m;
      f = -c * v;
      v += 0.5 * dt * f / m;
    }
    return std::fabs(v);
  };
  EXPECT_LT(final_speed(0.98 * dt_c), 1e-2);
  EXPECT_GT(final_speed(1.02 * dt_c), 1e2);
}

// The drag's virial in LAMMPS's Voigt order (xy = F_x r_y, xz = F_x r_z,
// yz = F_y r_z) contracted with the box's velocity gradient, component by
// component in the same order, is the power of the force at the flow's
// velocity G r: f . (G r), for a general upper-triangular gradient.
TEST(DragVirial, PairsWithTheBoxGradientToThePower)
{
  const double h[6] = {5.0, 7.0, 6.0, -1.2, 0.8, 2.5};
  const double h_rate[6] = {0.01, -0.02, 0.03, 0.4, -0.25, 0.7};
  double h_inv[6];
  box_inverse(h, h_inv);
  const ImposedFlow flow = box_flow(h_inv, h_rate, ORIGIN, AT_REST);
  const Vec3 f{0.3, -1.7, 0.9}, r{-2.0, 1.5, 3.25};
  double w[6];
  drag_virial(f, r, w);
  // the gradient in the virial's order: xx yy zz xy xz yz
  const double g[6] = {gradient(flow, 0, 0), gradient(flow, 1, 1), gradient(flow, 2, 2),
                       gradient(flow, 0, 1), gradient(flow, 0, 2), gradient(flow, 1, 2)};
  double contracted = 0.0;
  for (int k = 0; k < 6; k++) contracted += g[k] * w[k];
  EXPECT_NEAR(contracted, dot(f, flow_velocity(flow, r)), 1e-14);
  // and each component is one product of a force and a position component
  EXPECT_EQ(w[0], f.x * r.x);
  EXPECT_EQ(w[1], f.y * r.y);
  EXPECT_EQ(w[2], f.z * r.z);
  EXPECT_EQ(w[3], f.x * r.y);
  EXPECT_EQ(w[4], f.x * r.z);
  EXPECT_EQ(w[5], f.y * r.z);
}

// A point outside the periodic cell about the centre comes back by whole box
// vectors, into fractional coordinates [-1/2, 1/2]; a point inside is kept
// bit for bit; a non-periodic direction is never shifted.
TEST(ImageInCell, WrapsByWholeBoxVectorsIntoTheCellAboutTheCentre)
{
  const double h[6] = {5.0, 7.0, 6.0, -1.2, 0.8, 2.5};
  double h_inv[6];
  box_inverse(h, h_inv);
  const int periodic[3] = {1, 1, 1};
  const Vec3 inside{1.3, -2.9, 2.4};
  const Vec3 kept = image_in_cell(h, h_inv, periodic, inside);
  EXPECT_EQ(kept.x, inside.x);
  EXPECT_EQ(kept.y, inside.y);
  EXPECT_EQ(kept.z, inside.z);
  // inside + a - 2 b + c, with the box vectors a, b, c (columns of H)
  const Vec3 a{h[0], 0.0, 0.0}, b{h[5], h[1], 0.0}, c{h[4], h[3], h[2]};
  const Vec3 outside = inside + a - 2.0 * b + c;
  const Vec3 back = image_in_cell(h, h_inv, periodic, outside);
  EXPECT_NEAR(back.x, inside.x, 1e-13);
  EXPECT_NEAR(back.y, inside.y, 1e-13);
  EXPECT_NEAR(back.z, inside.z, 1e-13);
  // without periodicity along z, the shift along c stays
  const int open_z[3] = {1, 1, 0};
  const Vec3 along_c = image_in_cell(h, h_inv, open_z, inside + c);
  EXPECT_NEAR(along_c.x, inside.x + c.x, 1e-13);
  EXPECT_NEAR(along_c.y, inside.y + c.y, 1e-13);
  EXPECT_NEAR(along_c.z, inside.z + c.z, 1e-13);
}
