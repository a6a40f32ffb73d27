// Tests of the block layer (flow/block.hpp): the whole-grid block, its sliced metrics, the one-rank
// reducer, and the halo exchange against the periodic wrap written out by hand.
#include <gtest/gtest.h>

#include <vector>

#include "core/error.hpp"
#include "flow/block.hpp"
#include "stretched_axis.hpp"

using namespace fast::flow;
using fast::flow::test::stretched_axis;

namespace {

Grid test_grid(bool px, bool py, bool pz) {
  return Grid({stretched_axis(6, 0.0, 1.1, px), stretched_axis(5, -1.0, 1.3, py), stretched_axis(4, 2.0, 1.0, pz)});
}

// A value that names the global cell: distinct for every index.
double tag(int i, int j, int k) {
  return 10000.0 * i + 100.0 * j + k;
}

int wrap(int i, int n) {
  return (i % n + n) % n;
}

}  // namespace

TEST(Block, WholeGridIsOneBlockTouchingEveryFace) {
  const Grid g = test_grid(true, false, false);
  const Block b = Block::whole(g, {true, false, false});
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(b.offset[d], 0);
    EXPECT_EQ(b.local[d], g.n(d));
    EXPECT_EQ(b.global[d], g.n(d));
    EXPECT_TRUE(b.domain_face[d][0] && b.domain_face[d][1]);
  }
  EXPECT_EQ(b.cells(), g.cells());
  // a periodic direction has no physical boundary
  EXPECT_FALSE(b.on_boundary(0, 0));
  EXPECT_FALSE(b.on_boundary(0, 1));
  EXPECT_TRUE(b.on_boundary(1, 0));
  EXPECT_TRUE(b.on_boundary(2, 1));
  // the domain volume is the product of the axis lengths
  double v = 1;
  for (int d = 0; d < 3; ++d) v *= g.axes[d].max() - g.axes[d].min();
  EXPECT_DOUBLE_EQ(b.domain_volume, v);
}

TEST(Block, MetricsAreTheGridsIncludingGhosts) {
  const Grid g = test_grid(false, true, false);
  const Block b = Block::whole(g, {false, true, false});
  for (int d = 0; d < 3; ++d)
    for (int i = -1; i <= g.n(d); ++i) {
      EXPECT_EQ(b.metrics[d].w()[i], g.metrics[d].w()[i]) << d << " " << i;
      EXPECT_EQ(b.metrics[d].ih()[i], g.metrics[d].ih()[i]) << d << " " << i;
      EXPECT_EQ(b.metrics[d].xc()[i], g.metrics[d].xc()[i]) << d << " " << i;
    }
  // inside the grid they are the axis' own widths
  for (int i = 0; i < g.n(0); ++i) EXPECT_DOUBLE_EQ(b.metrics[0].w()[i], g.axes[0].width(i));
}

TEST(Block, OneRankReducerIsTheIdentity) {
  const Reducer r;
  EXPECT_EQ(r.ranks(), 1);
  EXPECT_EQ(r.sum(2.5), 2.5);
  EXPECT_EQ(r.max(-1.0), -1.0);
  EXPECT_EQ(r.min(3.0), 3.0);
  std::vector<double> v{1, 2, 3};
  r.sum(v);
  EXPECT_EQ(v, (std::vector<double>{1, 2, 3}));
}

// Periodic in x and z, bounded in y: after the exchange every ghost of a periodic direction holds
// its periodic image (edges and corners included); the ghosts of the bounded direction are left
// alone (the boundary conditions' business).
TEST(Block, HaloExchangeIsThePeriodicWrapEverywhere) {
  const Grid g = test_grid(true, false, true);
  const Block b = Block::whole(g, {true, false, true});
  for (int ghosts : {1, 2}) {
    const int nx = g.n(0), ny = g.n(1), nz = g.n(2);
    Field f({nx, ny, nz}, ghosts, -7.0);  // -7 marks a slot the exchange must not write
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) f(i, j, k) = tag(i, j, k);
    exchange_halos(f, b);
    const Box all = f.with_ghosts();
    for (int k = all.lo[2]; k < all.hi[2]; ++k)
      for (int j = all.lo[1]; j < all.hi[1]; ++j)
        for (int i = all.lo[0]; i < all.hi[0]; ++i) {
          const bool y_ghost = j < 0 || j >= ny;
          const double expect = y_ghost ? -7.0 : tag(wrap(i, nx), j, wrap(k, nz));
          ASSERT_EQ(f(i, j, k), expect) << ghosts << ": " << i << " " << j << " " << k;
        }
  }
}

TEST(Block, HaloExchangeOfABoundedDirectionWritesNothing) {
  const Grid g = test_grid(false, false, false);
  const Block b = Block::whole(g, {false, false, false});
  Field f({g.n(0), g.n(1), g.n(2)}, 1, 3.0);
  const std::vector<double> before(f.storage().begin(), f.storage().end());
  for (int d = 0; d < 3; ++d) exchange_halos(f, b, d);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), f.storage().begin()));
}

TEST(Block, PencilLayoutIsTheSquarestThatFits) {
  EXPECT_EQ(choose_pencils(1, 1, 1), (std::array<int, 2>{1, 1}));
  EXPECT_EQ(choose_pencils(4, 8, 8), (std::array<int, 2>{2, 2}));
  // 6 ranks on 12 x 4: 3 x 2 leaves 4 x 2 cells per rank, 6 x 1 leaves 2 x 4, 2 x 3 only 6 x 1.3
  EXPECT_EQ(choose_pencils(6, 12, 4), (std::array<int, 2>{3, 2}));
  EXPECT_EQ(choose_pencils(5, 3, 10), (std::array<int, 2>{1, 5}));
}

TEST(Block, ImpossibleLayoutsAreOneLineErrors) {
  // more ranks than the cells of y and z allow
  EXPECT_THROW(choose_pencils(4, 1, 3), fast::InputError);
  try {
    check_pencils({3, 1}, 4, 8, 8);
    FAIL() << "a layout of 3 ranks for 4 was accepted";
  } catch (const fast::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("parallel.pencils"), std::string::npos) << m;
    EXPECT_NE(m.find("[3, 1]"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  EXPECT_THROW(check_pencils({4, 1}, 4, 3, 8), fast::InputError);  // 4 ranks along 3 cells of y
  EXPECT_THROW(check_pencils({1, 4}, 4, 8, 3), fast::InputError);
  EXPECT_NO_THROW(check_pencils({2, 2}, 4, 2, 2));
}

TEST(Block, WithoutMpiThePencilIsTheWholeGrid) {
  const Grid g = test_grid(true, true, false);
  const Block b = Block::pencil(g, {true, true, false});
  EXPECT_EQ(b.reducer.ranks(), 1);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(b.local[d], g.n(d));
}
