#pragma once
// The block layer of the flow solver: this rank's part of the grid, the halo
// exchange and the reducer of domain-wide quantities. The launcher of loops is flow/launch.hpp.
//
//   Block     the cells this rank owns: global index of its local cell (0, 0, 0) (`offset`), its
//             cell counts (`local`), the global counts, which directions are periodic, which of
//             the six physical domain faces it touches, and the grid metrics sliced to it (local
//             index i of `metrics[d]` is global index offset[d] + i, ghosts -1 and local included).
//             Drivers take their loop bounds and metrics from the block, never from the global
//             Grid; kernels never see the decomposition.
//   Reducer   sum, max and min of per-rank partial values over all ranks: every domain-wide
//             quantity of the solver (Courant number and Δt, kinetic energy, divergence, outflow
//             balance, body loads) goes through it. One rank: the identity.
//   exchange_halos(field, block, d)   the ghost layers along d that hold another block's cells or
//             the periodic image (one rank: the periodic copies). Physical boundary conditions
//             are separate (flow/boundary.hpp) and apply only on domain faces.
// Directions are exchanged x, y, z in turn over the full extent (ghosts included) of the other two,
// so edge and corner ghosts end up consistent; the boundary conditions follow the same order.
//
// One rank: Block::whole() is the whole grid and the Reducer returns its argument. Many ranks
// (MPI): Block::pencil() gives each rank an x-pencil (all of x, a range of y and z), the Reducer an
// MPI_Allreduce over the decomposition's communicator and exchange_halos the neighbour exchange
// (MPI_Sendrecv of whole ghost planes); the drivers do not change.

#include <array>
#include <memory>
#include <span>

#include "flow/field.hpp"
#include "flow/grid.hpp"

namespace fast::flow {

struct Communicator;  // the MPI communicator of a decomposition (communicator.hpp; MPI stays out of headers)

// Combines per-rank partial results over all ranks of the run.
class Reducer {
 public:
  Reducer() = default;  // one rank, no MPI
  explicit Reducer(std::shared_ptr<const Communicator> comm) : comm_(std::move(comm)) {}
  int ranks() const;
  int rank() const;
  double sum(double local) const;
  double max(double local) const;
  double min(double local) const;
  // Element-wise sum of several partial sums at once (one message on many ranks).
  void sum(std::span<double> local) const;
  const Communicator* communicator() const { return comm_.get(); }
  // Bytes this rank has sent to other ranks in halo exchanges of blocks with this reducer.
  std::size_t halo_bytes_sent() const;

 private:
  std::shared_ptr<const Communicator> comm_;
};

struct Block {
  std::array<int, 3> global{};                       // cells of the whole grid per direction
  std::array<int, 3> offset{};                       // global index of local cell (0, 0, 0)
  std::array<int, 3> local{};                        // cells of this block per direction
  std::array<bool, 3> periodic{};                    // the direction wraps around
  std::array<std::array<bool, 2>, 3> domain_face{};  // [d][side]: the block touches that domain face
  std::array<int, 3> ranks{1, 1, 1};                 // ranks along each direction (x is never split)
  std::array<int, 3> coords{};                       // this rank's place in that rank grid
  std::array<std::array<int, 2>, 3> neighbour{{{-1, -1}, {-1, -1}, {-1, -1}}};  // rank across [d][side], -1 none
  std::array<AxisMetrics, 3> metrics;  // the grid's metrics for local indices -1..local[d]
  double domain_volume = 0.0;          // of the whole domain, m^3 (the same on every rank)
  Reducer reducer;

  // The whole grid as one block (one rank).
  static Block whole(const Grid& grid, std::array<bool, 3> periodic);
  // ... with the periodic directions of the grid's axes.
  static Block whole(const Grid& grid) {
    return whole(grid, {grid.axes[0].periodic, grid.axes[1].periodic, grid.axes[2].periodic});
  }
  // This rank's block of the x-pencil decomposition over all ranks of MPI_COMM_WORLD: x whole on
  // every rank, y split over pencils[0] ranks and z over pencils[1] (as evenly as the cells allow,
  // the first ranks taking one more). pencils = {0, 0}: chosen by choose_pencils(). Without MPI
  // (not initialised, or one rank) the whole grid. InputError (key parallel.pencils) when the layout
  // does not multiply to the rank count or puts more ranks than cells along a direction.
  static Block pencil(const Grid& grid, std::array<bool, 3> periodic, std::array<int, 2> pencils = {0, 0});

  int n(int d) const { return local[d]; }
  long long cells() const { return 1LL * local[0] * local[1] * local[2]; }
  // A physical boundary face of the domain (not periodic) that this block owns cells next to.
  bool on_boundary(int d, int side) const { return !periodic[d] && domain_face[d][side]; }
  // The interior cell box [0, local).
  Box interior() const { return {{0, 0, 0}, local}; }
};

// Cells {first, count} of part `part` when n cells are split over `parts` ranks (the first n % parts
// parts take one more): the rule of every decomposition and transpose.
std::array<int, 2> split_range(int n, int parts, int part);

// The pencil layout {p_y, p_z} for `ranks` ranks on ny x nz cells: p_y p_z = ranks, as square as
// possible, each at most the cells of its direction; InputError when none exists.
std::array<int, 2> choose_pencils(int ranks, int ny, int nz);
// InputError unless p_y p_z = ranks and p_y <= ny, p_z <= nz (one line naming the layout).
void check_pencils(std::array<int, 2> pencils, int ranks, int ny, int nz);

// Fill the ghost layers of `f` along direction d that belong to other blocks or to the periodic
// image of the domain, over the full extent (ghosts included) of the other two directions.
void exchange_halos(Field& f, const Block& block, int d);
// All three directions, x, y, z in turn.
void exchange_halos(Field& f, const Block& block);

}  // namespace fast::flow
