#include "flow/rotating_frame.hpp"

#include "flow/launch.hpp"

namespace fast::flow {

void add_coriolis(const Block& b, const RotatingFrame& frame, const VelocityField& u, const std::array<Box, 3>& boxes,
                  double dt_gamma, const FrameExemptFaces& exempt, VelocityField& r, VelocityField& u_next) {
  const Vec3d& om = frame.rotation;
  const std::ptrdiff_t s[3] = {1, u[0].stride_j(), u[0].stride_k()};
  const std::size_t nx = static_cast<std::size_t>(exempt.n[0]), ny = static_cast<std::size_t>(exempt.n[1]);
  for (int d = 0; d < 3; ++d) {
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    const double* w = b.metrics[d].w();
    const double* ih = b.metrics[d].ih();
    const double* ue1 = u[d1].view().p;
    const double* ue2 = u[d2].view().p;
    double* rd = r[d].view().p;
    double* un = u_next[d].view().p;
    const std::ptrdiff_t sd = s[d], s1 = s[d1], s2 = s[d2];
    // −2 (Ω × ū)_d = −2 (Ω_d1 ū_d2 − Ω_d2 ū_d1)
    const double c1 = 2.0 * om[d2], c2 = -2.0 * om[d1];
    const std::uint8_t* flag = exempt.empty() ? nullptr : exempt.flag[d].data();
    for_each_row(boxes[d], [&](int j, int k, int i0, int i1) {
      const std::ptrdiff_t row = s[1] * j + s[2] * k;
      const std::size_t frow = nx * (static_cast<std::size_t>(j) + ny * static_cast<std::size_t>(k));
      for (int i = i0; i < i1; ++i) {
        if (flag && flag[frow + static_cast<std::size_t>(i)]) continue;
        const int a = d == 0 ? i : d == 1 ? j : k;
        // linear interpolation along d between the cells a and a + 1, each the mean of its two faces
        const double wa = 0.5 * w[a + 1] * ih[a], wb = 0.5 * w[a] * ih[a];
        const std::ptrdiff_t o = row + i, o2 = o + sd;
        const double v1 = 0.5 * (wa * (ue1[o] + ue1[o - s1]) + wb * (ue1[o2] + ue1[o2 - s1]));
        const double v2 = 0.5 * (wa * (ue2[o] + ue2[o - s2]) + wb * (ue2[o2] + ue2[o2 - s2]));
        const double coriolis = c1 * v1 + c2 * v2;
        rd[o] += coriolis;
        un[o] += dt_gamma * coriolis;
      }
    });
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
