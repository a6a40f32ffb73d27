#include "flow/rotating_frame.hpp"

#include "flow/launch.hpp"

namespace fast::flow {

void add_coriolis(const Block& b, const RotatingFrame& frame, const VelocityField& u,
                       const std::array<Box, 3>& boxes, double dt_gamma, const FrameExemptFaces& exempt,
                       VelocityField& r, VelocityField& u_next) {
  const Vec3d& om = frame.rotation;
  for (int d = 0; d < 3; ++d) {
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    const double* w = b.metrics[d].w();
    const double* ih = b.metrics[d].ih();
    auto ud = u[d].view(), ue1 = u[d1].view(), ue2 = u[d2].view();
    auto rd = r[d].view(), un = u_next[d].view();
    const bool any_exempt = !exempt.empty();
    for_each(boxes[d], [&](int i, int j, int k) {
      if (any_exempt && exempt.exempt(d, i, j, k)) return;
      const int idx[3] = {i, j, k};
      const int a = idx[d];
      // weights of the cells a and a+1 in the linear interpolation to the face between them
      const double wa = 0.5 * w[a + 1] * ih[a], wb = 0.5 * w[a] * ih[a];
      int up[3] = {i, j, k};
      up[d] += 1;
      // component e at the d-face: the mean of its two faces in each of the two cells along d
      auto at_face = [&](const ConstFieldView& v, int e) {
        int lo[3] = {i, j, k}, uplo[3] = {up[0], up[1], up[2]};
        lo[e] -= 1;
        uplo[e] -= 1;
        return 0.5 * (wa * (v(i, j, k) + v(lo[0], lo[1], lo[2])) +
                      wb * (v(up[0], up[1], up[2]) + v(uplo[0], uplo[1], uplo[2])));
      };
      Vec3d vel{};
      vel[d] = ud(i, j, k);
      vel[d1] = at_face(ue1, d1);
      vel[d2] = at_face(ue2, d2);
      const double coriolis = -2.0 * (om[d1] * vel[d2] - om[d2] * vel[d1]);
      rd(i, j, k) += coriolis;
      un(i, j, k) += dt_gamma * coriolis;
    });
  }
}

void add_frame_potential(const Block& b, const RotatingFrame& frame, const Vec3d& v_inf, Field& p) {
  const double* xc[3] = {b.metrics[0].xc(), b.metrics[1].xc(), b.metrics[2].xc()};
  auto v = p.view();
  for_each(b.interior(),
           [&](int i, int j, int k) { v(i, j, k) += frame.potential({xc[0][i], xc[1][j], xc[2][k]}, v_inf); });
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
