// The outputs' side of a run on several ranks (flow/rank_io.hpp, flow/probes.hpp) on 1-4 ranks:
// gather_state tiles the whole ghosted arrays exactly (every stored value, domain-face ghosts
// included, is the tag of the global cell it stands for), scatter_state gives every rank its block
// with all ghosts, the statistics' sums travel the same way, and the probe shares summed over the ranks are bitwise the
// whole-grid sample; rank 0's decisions and errors reach every rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "flow/probes.hpp"
#include "flow/rank_io.hpp"
#include "flow/solver.hpp"

using namespace fast::flow;

namespace {

Axis axis(int n, double length, bool periodic, double stretch) {
  Axis a;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    a.faces.push_back(length * (s + stretch * s * (1 - s)));
  }
  a.periodic = periodic;
  return a;
}

// A value that names field c and global stored index (i, j, k), ghosts -1 and n included.
double tag(int c, int i, int j, int k, double sign) {
  return sign * (1e6 * c + (i + 1) + 100.0 * (j + 1) + 10000.0 * (k + 1));
}

// Every stored value of the four state fields of `s` (its block, ghosts included) set from f, or
// checked against it; returns the number of mismatches.
template <class F>
int visit(FlowSolver& s, F f, bool set) {
  const Block& b = s.block();
  int bad = 0;
  for (int c = 0; c < 4; ++c) {
    Field& field = c < 3 ? s.state().u[c] : s.state().p;
    for (int k = -1; k <= b.n(2); ++k)
      for (int j = -1; j <= b.n(1); ++j)
        for (int i = -1; i <= b.n(0); ++i) {
          const double v = f(c, b.offset[0] + i, b.offset[1] + j, b.offset[2] + k);
          if (set)
            field(i, j, k) = v;
          else if (field(i, j, k) != v)
            ++bad;
        }
  }
  return bad;
}

BoundarySet mixed_boundaries() {
  BoundarySet bc;  // x periodic, y walls, z periodic
  bc.faces[2].type = BoundaryType::wall;
  bc.faces[3].type = BoundaryType::wall;
  return bc;
}

}  // namespace

TEST(MpiRankIo, GatherTilesTheWholeArraysAndScatterFillsEveryGhost) {
  const RankGroup ranks;
  if (!ranks.several()) GTEST_SKIP() << "one rank: the solver is the whole grid";
  for (const bool periodic_y : {false, true}) {
    SCOPED_TRACE(periodic_y ? "all periodic" : "walls in y");
    const BoundarySet bc = periodic_y ? BoundarySet{} : mixed_boundaries();
    const Grid g({axis(6, 1.0, true, 0.0), axis(7, 2.0, periodic_y, 0.3), axis(5, 1.5, true, 0.0)});
    FlowSolver dist(g, bc, SolverSettings{});
    std::unique_ptr<FlowSolver> whole;
    SolverSettings one;
    one.single_rank = true;
    if (ranks.root()) whole = std::make_unique<FlowSolver>(g, bc, one);
    dist.state().step = 17;
    dist.state().time = 0.25;
    dist.state().dt = 0.01;
    visit(
        dist, [](int c, int i, int j, int k) { return tag(c, i, j, k, 1.0); }, true);
    gather_state(dist, whole.get());
    if (ranks.root()) {
      EXPECT_EQ(visit(
                    *whole, [](int c, int i, int j, int k) { return tag(c, i, j, k, 1.0); }, false),
                0);
      EXPECT_EQ(whole->state().step, 17);
      EXPECT_EQ(whole->state().time, 0.25);
      visit(
          *whole, [](int c, int i, int j, int k) { return tag(c, i, j, k, -1.0); }, true);
      whole->state().step = 23;
    }
    scatter_state(whole.get(), dist);
    EXPECT_EQ(visit(
                  dist, [](int c, int i, int j, int k) { return tag(c, i, j, k, -1.0); }, false),
              0)
        << "rank " << ranks.rank();
    EXPECT_EQ(dist.state().step, 23);
  }
}

// The time-averaging sums of every block tile rank 0's whole-grid sums (each value the tag of its
// moment and global cell), the scalars are rank 0's, and the scatter gives each block its part back.
TEST(MpiRankIo, StatisticsGatherAndScatterTileTheWholeGrid) {
  const RankGroup ranks;
  if (!ranks.several()) GTEST_SKIP() << "one rank: the statistics are the whole grid's";
  const Grid g({axis(6, 1.0, true, 0.0), axis(7, 2.0, false, 0.3), axis(5, 1.5, true, 0.0)});
  const FlowSolver dist(g, mixed_boundaries(), SolverSettings{});
  const Block& b = dist.block();
  StatisticsSpec spec;
  spec.enabled = true;
  FieldStatistics mine(spec, g, b.local);
  std::unique_ptr<FieldStatistics> whole;
  if (ranks.root()) whole = std::make_unique<FieldStatistics>(spec, g);
  const auto each_cell = [&](auto f) {
    for (int m = 0; m < moment_count; ++m)
      for (int k = 0; k < b.n(2); ++k)
        for (int j = 0; j < b.n(1); ++j)
          for (int i = 0; i < b.n(0); ++i)
            f(m, static_cast<std::size_t>(i + b.n(0) * (j + b.n(1) * k)), b.offset[0] + i, b.offset[1] + j,
              b.offset[2] + k);
  };
  each_cell([&](int m, std::size_t c, int i, int j, int k) { mine.sums().sum[m][c] = tag(m, i, j, k, 1.0); });
  mine.sums().weight = 0.5, mine.sums().samples = 7, mine.sums().last_time = 2.5, mine.sums().started = true;
  gather_statistics(mine, b, whole.get());
  if (ranks.root()) {
    int bad = 0;
    for (int m = 0; m < moment_count; ++m)
      for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 7; ++j)
          for (int i = 0; i < 6; ++i)
            bad += whole->sums().sum[m][static_cast<std::size_t>(i + 6 * (j + 7 * k))] != tag(m, i, j, k, 1.0);
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(whole->sums().samples, 7);
    EXPECT_EQ(whole->sums().weight, 0.5);
    for (auto& v : whole->sums().sum)
      for (double& x : v) x = -x;
    whole->sums().samples = 9, whole->sums().weight = 0.75, whole->sums().last_time = 3.0;
  }
  gather_statistics(FieldStatistics(StatisticsSpec{}, g, b.local), b, whole.get());  // disabled: nothing
  scatter_statistics(whole.get(), b, mine);
  int bad = 0;
  each_cell([&](int m, std::size_t c, int i, int j, int k) { bad += mine.sums().sum[m][c] != tag(m, i, j, k, -1.0); });
  EXPECT_EQ(bad, 0) << "rank " << ranks.rank();
  EXPECT_EQ(mine.sums().samples, 9);
  EXPECT_EQ(mine.sums().weight, 0.75);
  EXPECT_EQ(mine.sums().last_time, 3.0);
  EXPECT_TRUE(mine.sums().started);
}

// The shares of every rank summed (as fast-flow sums them) are the whole grid's sample bit for
// bit, for points inside blocks, on block boundaries, on walls and at the domain corners.
TEST(MpiRankIo, ProbeSharesSumToTheWholeGridSample) {
  const RankGroup ranks;
  const BoundarySet bc = mixed_boundaries();
  const Grid g({axis(6, 1.0, true, 0.0), axis(8, 2.0, false, 0.3), axis(6, 1.5, true, 0.2)});
  FlowSolver dist(g, bc, SolverSettings{});
  SolverSettings one;
  one.single_rank = true;
  std::unique_ptr<FlowSolver> whole;
  if (ranks.root()) {
    whole = std::make_unique<FlowSolver>(g, bc, one);
    visit(
        *whole, [](int c, int i, int j, int k) { return std::sin(0.7 * i + 1.3 * j - 0.4 * k + c); }, true);
  }
  if (ranks.several()) {
    scatter_state(whole.get(), dist);
  } else {
    visit(
        dist, [](int c, int i, int j, int k) { return std::sin(0.7 * i + 1.3 * j - 0.4 * k + c); }, true);
  }
  std::vector<std::array<double, 3>> points = {
      {0.5, 1.0, 0.75}, {0.0, 0.0, 0.0}, {1.0, 2.0, 1.5}, {0.33, 0.01, 1.49}, {0.9, 1.99, 0.02}};
  for (int j = 0; j <= 8; ++j) points.push_back({0.4, g.axes[1].faces[j], g.axes[2].faces[j % 7]});
  for (int j = 0; j < 8; ++j) points.push_back({0.6, g.axes[1].centre(j), g.axes[2].centre(j % 6)});
  std::vector<double> sums;
  for (const auto& x : points)
    for (double v : sample_point_share(dist, x)) sums.push_back(v);
  dist.block().reducer.sum(sums);
  if (!ranks.root()) return;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const Sample s = sample_point(*whole, points[p]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(sums[4 * p + static_cast<std::size_t>(c)], s.velocity[c]) << p << " " << c;
    EXPECT_EQ(sums[4 * p + 3], s.pressure) << p;
  }
}

TEST(MpiRankIo, RootDecisionsAndErrorsReachEveryRank) {
  const RankGroup ranks;
  EXPECT_TRUE(ranks.agree(ranks.root()));
  EXPECT_EQ(ranks.broadcast(ranks.root() ? 2.5 : -1.0), 2.5);
  EXPECT_EQ(ranks.broadcast(ranks.root() ? std::string("rank zero") : std::string()), "rank zero");
  EXPECT_TRUE(ranks.any(ranks.rank() == ranks.size() - 1));
  EXPECT_FALSE(ranks.any(false));
  try {
    ranks.on_root([] { throw fast::InputError(fast::ErrorContext{.key = "k", .expected = "x"}); });
    ADD_FAILURE() << "no error on rank " << ranks.rank();
  } catch (const fast::InputError& e) {
    EXPECT_STREQ(e.what(), "k: expected x");
  }
  EXPECT_THROW(ranks.on_root([] { throw fast::RuntimeError("disk"); }), fast::RuntimeError);
  EXPECT_NO_THROW(ranks.on_root([] {}));
}
