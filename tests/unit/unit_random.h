// Random 3-vectors for the unit tests.
#ifndef LUBCONTACT_UNIT_RANDOM_H
#define LUBCONTACT_UNIT_RANDOM_H

#include "lubcontact_kernels.h"

#include <random>

// components uniform in [-scale, scale]
inline LubContact::Vec3 random_vec3(std::mt19937 &gen, double scale)
{
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(gen), u(gen), u(gen)};
}

#endif
