#pragma once
// The block layer of the flow solver (issue 13, item 1): this rank's part of the grid, the halo
// exchange and the reducer of domain-wide quantities. The launcher of loops is flow/launch.hpp.
//
//   Block     the cells this rank owns: global index of its local cell (0, 0, 0) (`offset`), its
//             cell counts (`local`), the global counts, which directions are periodic, which of
//             the six physical domain faces it touches, and the grid metrics sliced to it (local
//             index i of `metrics[d]` is global index offset[d] + i, ghosts -1 and local included).
//             Drivers take their loop bounds and metrics from the block, never from the global
//             Grid; kernels never see the decomposition.
//   Reducer   sum, max and min of per-rank partial values over all ranks: every domain-wide
//             quantity (Courant number and Δt, kinetic energy, divergence, outflow balance, body
//             loads, subgrid averages) goes through it. One rank: the identity.
//   exchange_halos(field, block, d)   the ghost layers along d that hold another block's cells or
//             the periodic image (one rank: the periodic copies). Physical boundary conditions
//             are separate (flow/boundary.hpp) and apply only on domain faces.
// Directions are exchanged x, y, z in turn over the full extent (ghosts included) of the other two,
// so edge and corner ghosts end up consistent; the boundary conditions follow the same order.
//
// The solver runs on one rank today: Block::whole() is the whole grid and the Reducer returns its
// argument. The MPI decomposition fills the same fields (offset, local, neighbours) and gives the
// Reducer a communicator; no driver changes.

#include <array>
#include <span>

#include "flow/field.hpp"
#include "flow/grid.hpp"

namespace fast::flow {

// Combines per-rank partial results over all ranks of the run.
class Reducer {
 public:
  int ranks() const { return 1; }
  int rank() const { return 0; }
  double sum(double local) const { return local; }
  double max(double local) const { return local; }
  double min(double local) const { return local; }
  // Element-wise sum of several partial sums at once (one message on many ranks).
  void sum(std::span<double> local) const { (void)local; }
};

struct Block {
  std::array<int, 3> global{};                       // cells of the whole grid per direction
  std::array<int, 3> offset{};                       // global index of local cell (0, 0, 0)
  std::array<int, 3> local{};                        // cells of this block per direction
  std::array<bool, 3> periodic{};                    // the direction wraps around
  std::array<std::array<bool, 2>, 3> domain_face{};  // [d][side]: the block touches that domain face
  std::array<AxisMetrics, 3> metrics;                // the grid's metrics for local indices -1..local[d]
  Reducer reducer;

  // The whole grid as one block (one rank).
  static Block whole(const Grid& grid, std::array<bool, 3> periodic);

  int n(int d) const { return local[d]; }
  long long cells() const { return 1LL * local[0] * local[1] * local[2]; }
  // A physical boundary face of the domain (not periodic) that this block owns cells next to.
  bool on_boundary(int d, int side) const { return !periodic[d] && domain_face[d][side]; }
  // The interior cell box [0, local).
  Box interior() const { return {{0, 0, 0}, local}; }
  // Sum of cell volumes of the whole domain, m^3 (the same on every rank).
  double domain_volume = 0.0;
};

// Fill the ghost layers of `f` along direction d that belong to other blocks or to the periodic
// image of the domain, over the full extent (ghosts included) of the other two directions.
void exchange_halos(Field& f, const Block& block, int d);
// All three directions, x, y, z in turn.
void exchange_halos(Field& f, const Block& block);

}  // namespace fast::flow
