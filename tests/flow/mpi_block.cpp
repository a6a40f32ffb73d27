// The block layer on several MPI ranks (run by mpirun on 1-4 ranks): the pencils tile the grid,
// each block's metrics are the grid's at its offset, the halo exchange gives every ghost the value
// of the global cell it stands for (periodic wrap or neighbour, written out from global indices),
// and the reducer's sum, max and min are the closed forms over the ranks.
#include <gtest/gtest.h>
#include <mpi.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "flow/block.hpp"
#include "stretched_axis.hpp"

using namespace fast::flow;
using fast::flow::test::stretched_axis;

namespace {

int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

Grid test_grid(std::array<bool, 3> periodic) {
  return Grid({stretched_axis(5, 0.0, 1.1, periodic[0]), stretched_axis(7, -1.0, 1.2, periodic[1]),
               stretched_axis(6, 2.0, 0.9, periodic[2])});
}

double tag(int i, int j, int k) {
  return 10000.0 * i + 100.0 * j + k;
}

}  // namespace

TEST(MpiBlock, PencilsTileTheGrid) {
  const Grid g = test_grid({false, false, true});
  const Block b = Block::pencil(g, {false, false, true});
  EXPECT_EQ(b.reducer.ranks(), world_size());
  EXPECT_EQ(b.local[0], g.n(0));  // x is never split
  EXPECT_EQ(b.ranks[1] * b.ranks[2], world_size());
  // every global cell is owned by exactly one rank
  std::vector<int> owner(static_cast<std::size_t>(g.cells()), 0);
  for (int k = 0; k < b.n(2); ++k)
    for (int j = 0; j < b.n(1); ++j)
      for (int i = 0; i < b.n(0); ++i)
        ++owner[static_cast<std::size_t>(i + g.n(0) * ((b.offset[1] + j) + g.n(1) * (b.offset[2] + k)))];
  MPI_Allreduce(MPI_IN_PLACE, owner.data(), static_cast<int>(owner.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  for (int o : owner) ASSERT_EQ(o, 1);
  // the domain faces a block touches are those at the ends of its ranges
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(b.domain_face[d][0], b.offset[d] == 0) << d;
    EXPECT_EQ(b.domain_face[d][1], b.offset[d] + b.local[d] == g.n(d)) << d;
  }
}

TEST(MpiBlock, MetricsAreTheGridsAtTheOffset) {
  const Grid g = test_grid({true, false, false});
  const Block b = Block::pencil(g, {true, false, false});
  for (int d = 0; d < 3; ++d)
    for (int i = -1; i <= b.n(d); ++i) {
      EXPECT_EQ(b.metrics[d].w()[i], g.metrics[d].w()[b.offset[d] + i]) << d << " " << i;
      EXPECT_EQ(b.metrics[d].ih()[i], g.metrics[d].ih()[b.offset[d] + i]) << d << " " << i;
    }
}

// Every combination of periodic and bounded y and z (x periodic or not): after the exchange a
// ghost holds the tag of the global cell it stands for; a ghost beyond a bounded domain face keeps
// its sentinel (the boundary conditions' business). Mismatches are counted, not asserted, so that
// every rank goes through the same exchanges whatever it finds (no rank leaves a collective early).
TEST(MpiBlock, HaloExchangeGivesEveryGhostItsGlobalCell) {
  for (int mask = 0; mask < 8; ++mask) {
    long long wrong = 0;
    const std::array<bool, 3> periodic{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
    const Grid g = test_grid(periodic);
    const Block b = Block::pencil(g, periodic);
    Field f(b.local, 1, -7.0);
    for (int k = 0; k < b.n(2); ++k)
      for (int j = 0; j < b.n(1); ++j)
        for (int i = 0; i < b.n(0); ++i) f(i, j, k) = tag(b.offset[0] + i, b.offset[1] + j, b.offset[2] + k);
    exchange_halos(f, b);
    const Box all = f.with_ghosts();
    for (int k = all.lo[2]; k < all.hi[2]; ++k)
      for (int j = all.lo[1]; j < all.hi[1]; ++j)
        for (int i = all.lo[0]; i < all.hi[0]; ++i) {
          int idx[3] = {b.offset[0] + i, b.offset[1] + j, b.offset[2] + k};
          bool outside = false;
          for (int d = 0; d < 3; ++d) {
            if (idx[d] >= 0 && idx[d] < g.n(d)) continue;
            if (periodic[d])
              idx[d] = (idx[d] + g.n(d)) % g.n(d);
            else
              outside = true;
          }
          const double expect = outside ? -7.0 : tag(idx[0], idx[1], idx[2]);
          if (f(i, j, k) != expect) ++wrong;
        }
    EXPECT_EQ(wrong, 0) << "periodic mask " << mask << ", rank " << b.reducer.rank();
  }
}

TEST(MpiBlock, ReducerGivesTheClosedForms) {
  const Block b = Block::pencil(test_grid({false, false, false}), {false, false, false});
  const int n = world_size(), r = b.reducer.rank();
  EXPECT_EQ(b.reducer.sum(r + 1.0), 0.5 * n * (n + 1));
  EXPECT_EQ(b.reducer.max(r + 1.0), n);
  EXPECT_EQ(b.reducer.min(r + 1.0), 1.0);
  std::vector<double> v{1.0, double(r)};
  b.reducer.sum(v);
  EXPECT_EQ(v[0], n);
  EXPECT_EQ(v[1], 0.5 * n * (n - 1));
}

TEST(MpiBlock, ALayoutThatDoesNotMultiplyToTheRanksIsRefused) {
  const Grid g = test_grid({false, false, false});
  EXPECT_THROW(Block::pencil(g, {false, false, false}, {world_size() + 1, 1}), fast::InputError);
}
