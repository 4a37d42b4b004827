// Unit tests of the drag physics in lubcontact_drag.h: the imposed flow of a
// deforming box, its spin, and the Stokes drag of one sphere.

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

const double ORIGIN[3] = {0.0, 0.0, 0.0};
const double AT_REST[3] = {0.0, 0.0, 0.0};

}    // namespace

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
      EXPECT_NEAR(flow.grad[a][b], (a == 0 && b == 1) ? gdot : 0.0, 1e-15) << a << b;
  const double x[3] = {4.0, 3.0, -1.0};
  double u[3];
  flow_velocity(flow, x, u);
  EXPECT_NEAR(u[0], gdot * 3.0, 1e-15);
  EXPECT_EQ(u[1], 0.0);
  EXPECT_EQ(u[2], 0.0);
  double spin[3];
  flow_spin(flow, spin);
  EXPECT_EQ(spin[0], 0.0);
  EXPECT_EQ(spin[1], 0.0);
  EXPECT_NEAR(spin[2], -0.5 * gdot, 1e-15);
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
          EXPECT_NEAR(flow.grad[a][b], (a == c.a && b == c.b) ? gdot : 0.0, 1e-15)
              << "tilt " << c.voigt << " entry " << a << b;
      double spin[3];
      flow_spin(flow, spin);
      for (int k = 0; k < 3; k++)
        EXPECT_NEAR(spin[k], (k == c.spin_k) ? c.spin_sign * 0.5 * gdot : 0.0, 1e-15);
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
  const double x0[3] = {1.0, 2.0, 3.0}, u0[3] = {0.5, 0.0, -0.25};
  const ImposedFlow flow = box_flow(h_inv, h_rate, x0, u0);
  const double x[3] = {3.0, -1.0, 4.0};
  double u[3], spin[3];
  flow_velocity(flow, x, u);
  flow_spin(flow, spin);
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(u[k], e[k] * (x[k] - x0[k]) + u0[k], 1e-15);
    EXPECT_EQ(spin[k], 0.0);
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
  const double x[3] = {1.0, 2.0, 3.0};
  // box vectors b (columns of H) and their rates
  const double b[3][3] = {{h[0], 0, 0}, {h[5], h[1], 0}, {h[4], h[3], h[2]}};
  const double bdot[3][3] = {
      {h_rate[0], 0, 0}, {h_rate[5], h_rate[1], 0}, {h_rate[4], h_rate[3], h_rate[2]}};
  double u[3];
  flow_velocity(flow, x, u);
  for (int v = 0; v < 3; v++) {
    const double image[3] = {x[0] + b[v][0], x[1] + b[v][1], x[2] + b[v][2]};
    double u_image[3];
    flow_velocity(flow, image, u_image);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(u_image[k] - u[k], bdot[v][k], 1e-14) << v << k;
  }
}

TEST(StokesDrag, ForceTorqueAndPower)
{
  const double eta = 0.1, a = 0.7;
  const double v[3] = {1.0, -2.0, 0.5}, w[3] = {0.3, 0.0, -1.0};
  const double u[3] = {0.5, 0.0, 0.0}, spin[3] = {0.0, 0.0, -0.25};
  const SphereDrag d = stokes_drag(eta, a, v, w, u, spin, true);
  const double ct = 6.0 * M_PI * eta * a, cr = 8.0 * M_PI * eta * a * a * a;
  double power = 0.0;
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(d.force[k], -ct * (v[k] - u[k]), 1e-15);
    EXPECT_NEAR(d.torque[k], -cr * (w[k] - spin[k]), 1e-15);
    power -= d.force[k] * (v[k] - u[k]) + d.torque[k] * (w[k] - spin[k]);
  }
  EXPECT_NEAR(d.power, power, 1e-14);
  EXPECT_GT(d.power, 0.0);

  const SphereDrag no_rotation = stokes_drag(eta, a, v, w, u, spin, false);
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(no_rotation.force[k], d.force[k]);
    EXPECT_EQ(no_rotation.torque[k], 0.0);
  }
}

TEST(StokesDrag, NothingOnASphereThatMovesWithTheFlow)
{
  const double v[3] = {0.4, -0.1, 0.2}, w[3] = {0.0, 0.1, -0.3};
  const SphereDrag d = stokes_drag(0.1, 0.5, v, w, v, w, true);
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(d.force[k], 0.0);
    EXPECT_EQ(d.torque[k], 0.0);
  }
  EXPECT_EQ(d.power, 0.0);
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
