// Several random values in one fixed order, whatever the compiler. Eigen::Vector3d(g(rng),
// g(rng), g(rng)) draws its components in an unspecified order (gcc's code draws the last argument
// first, clang's the first), so one seed gave two different synthetic scans. draws<N> draws the
// last value first: gcc's order, which keeps every scan and figure made here before the same.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace c2c {

template <std::size_t N, class Dist, class Rng>
std::array<double, N> draws(Dist& dist, Rng& rng) {
  std::array<double, N> v;
  for (std::size_t i = N; i-- > 0;) v[i] = dist(rng);
  return v;
}

template <class Dist, class Rng>
Eigen::Vector3d draw_vector(Dist& dist, Rng& rng) {
  const std::array<double, 3> v = draws<3>(dist, rng);
  return {v[0], v[1], v[2]};
}

}  // namespace c2c
