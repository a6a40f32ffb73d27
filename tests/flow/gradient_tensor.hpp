#pragma once
// The solver's α_ij = ∂u_j/∂x_i (GradientTensor, 1/s) from a Cartesian velocity gradient written
// the usual way, G_ij = ∂u_i/∂x_j (α = Gᵀ), for the tests of the subgrid model and the vortex
// criteria.
#include <cstddef>

#include "flow/sgs_vreman.hpp"

namespace fast::flow::test {

inline GradientTensor alpha_of(const double G[3][3]) {
  GradientTensor a{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = G[j][i];
  return a;
}

}  // namespace fast::flow::test
