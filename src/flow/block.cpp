#include "flow/block.hpp"

namespace fast::flow {

namespace {

// Local metrics -1..n of the global ones from index `offset` on.
AxisMetrics slice(const AxisMetrics& g, int offset, int n) {
  AxisMetrics m;
  m.n = n;
  const auto part = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + offset, v.begin() + offset + n + 2 * AxisMetrics::ghosts);
  };
  m.width = part(g.width);
  m.inv_width = part(g.inv_width);
  m.centre = part(g.centre);
  m.dist = part(g.dist);
  m.inv_dist = part(g.inv_dist);
  return m;
}

}  // namespace

Block Block::whole(const Grid& grid, std::array<bool, 3> periodic) {
  Block b;
  b.periodic = periodic;
  b.domain_volume = 1.0;
  for (int d = 0; d < 3; ++d) {
    b.global[d] = b.local[d] = grid.n(d);
    b.offset[d] = 0;
    b.domain_face[d] = {true, true};
    b.metrics[d] = slice(grid.metrics[d], 0, grid.n(d));
    b.domain_volume *= grid.axes[d].length();
  }
  return b;
}

void exchange_halos(Field& f, const Block& block, int d) {
  // one rank: only a periodic direction has halos (its own image); a bounded one has none
  if (!block.periodic[d]) return;
  const Box b = f.with_ghosts();
  const std::ptrdiff_t s[3] = {1, f.stride_j(), f.stride_k()};
  // the two in-plane directions: p slow, q fast
  const int p = d == 2 ? 1 : 2, q = d == 0 ? 1 : 0;
  const int n = f.n()[d];
  const std::ptrdiff_t sn = s[d] * n;
  double* v = f.view().p;
  const long long plane = 1LL * (b.hi[p] - b.lo[p]) * (b.hi[q] - b.lo[q]);
  for (int g = 1; g <= f.ghosts(); ++g) {
    const std::ptrdiff_t lo = s[d] * (-g), hi = s[d] * (n - 1 + g);
#pragma omp parallel for schedule(static) if (parallel_worth(plane))
    for (int a = b.lo[p]; a < b.hi[p]; ++a)
      for (int c = b.lo[q]; c < b.hi[q]; ++c) {
        const std::ptrdiff_t o = s[p] * a + s[q] * c;
        v[o + lo] = v[o + lo + sn];
        v[o + hi] = v[o + hi - sn];
      }
  }
}

void exchange_halos(Field& f, const Block& block) {
  for (int d = 0; d < 3; ++d) exchange_halos(f, block, d);
}

}  // namespace fast::flow
