#include "flow/rotating_frame.hpp"

#include "flow/launch.hpp"
#include "flow/momentum_kernels.hpp"

namespace fast::flow {

void undo_coriolis(const Block& b, const RotatingFrame& frame, const VelocityField& u,
                   const std::vector<std::array<int, 4>>& faces, double dt_gamma, VelocityField& r,
                   VelocityField& u_next) {
  const Vec3d& om = frame.rotation;
  const std::ptrdiff_t s[3] = {1, u[0].stride_j(), u[0].stride_k()};
  for (const auto& f : faces) {
    const int a = f[0], bb = (a + 1) % 3, c = (a + 2) % 3;
    const int idx[3] = {f[1], f[2], f[3]};
    const int ia = idx[a];
    kernels::MomentumMetrics m{};
    m.wa0 = b.metrics[a].w()[ia];
    m.wa1 = b.metrics[a].w()[ia + 1];
    m.iha = b.metrics[a].ih()[ia];
    const std::ptrdiff_t o = idx[0] + s[1] * idx[1] + s[2] * idx[2];
    const double cor =
        kernels::coriolis(u[bb].view().p, u[c].view().p, o, s[a], s[bb], s[c], m, 2.0 * om[c], -2.0 * om[bb]);
    r[a].view().p[o] -= cor;
    u_next[a].view().p[o] -= dt_gamma * cor;
  }
}

void add_frame_potential(const Block& b, const RotatingFrame& frame, const Vec3d& v_inf, Field& p) {
  const double* xc[3] = {b.metrics[0].xc(), b.metrics[1].xc(), b.metrics[2].xc()};
  auto v = p.view();
  for_each(b.interior(), [&](int i, int j, int k) {
    v(i, j, k) += frame.potential({xc[0][i], xc[1][j], xc[2][k]}, v_inf);
  });
}

double frame_potential_gradient(const Grid& g, const RotatingFrame& frame, const Vec3d& v_inf, int d, int i, int j,
                                int k) {
  const int idx[3] = {i, j, k};
  Vec3d lo{}, hi{};
  for (int e = 0; e < 3; ++e) lo[e] = hi[e] = g.metrics[e].xc()[idx[e]];
  hi[d] = g.metrics[d].xc()[idx[d] + 1];
  return (frame.potential(hi, v_inf) - frame.potential(lo, v_inf)) * g.metrics[d].ih()[idx[d]];
}

}  // namespace fast::flow
