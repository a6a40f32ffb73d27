#pragma once
// Sampling of the flow at points: each staggered component is interpolated trilinearly from its
// own positions (faces along its direction, cell centres across), the pressure from the cell
// centres; ghost values (boundary conditions) are used near the boundary, so a point on a wall
// gets the wall velocity.

#include <array>

#include "flow/solver.hpp"

namespace fast::flow {

struct Sample {
  std::array<double, 3> velocity{};  // m/s
  double pressure = 0.0;             // kinematic, m^2/s^2
};

Sample sample_point(const FlowSolver& solver, const std::array<double, 3>& x);

// This rank's share of the sample at x on a distributed solver: {u, v, w, p} (m/s, m^2/s^2), each
// value computed here when this rank owns the low corner of its interpolation stencil (the block
// holding the cell of that corner, the -1 ghost counting with cell 0) and -0.0 otherwise. -0.0 is
// the additive identity, so a sum over the ranks gives every value bitwise as its owner computed
// it, with the arithmetic of sample_point() on the whole grid. One rank: sample_point().
std::array<double, 4> sample_point_share(const FlowSolver& solver, const std::array<double, 3>& x);

// The trilinear interpolation at x of this block's part of f (index i along d at the face i + 1
// when staggered[d], else at the cell centre; one ghost layer valid) when the block owns the
// stencil's low corner as above, else -0.0: summed over the ranks, the value.
double interpolate_share(const Grid& grid, const Block& block, const Field& f, std::array<bool, 3> staggered,
                         const std::array<double, 3>& x);

// Cell-centred vorticity (1/s) at interior cell (i, j, k) of the solver's block (local indices, ghosts
// valid): the mean of the edge values around the centre.
std::array<double, 3> cell_vorticity(const FlowSolver& solver, int i, int j, int k);

}  // namespace fast::flow
