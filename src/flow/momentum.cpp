#include "flow/momentum.hpp"

#include "flow/launch.hpp"
#include "flow/momentum_kernels.hpp"

namespace fast::flow {

Box update_box(const Block& block, int d) {
  Box b = block.interior();
  if (block.on_boundary(d, 1)) b.hi[d] = block.n(d) - 1;
  return b;
}

namespace {

// R and the fused update of component A along one row (j, k), i in [i0, i1): a branch-free
// loop the compiler can vectorise; UseOld = false on the first RK stage (zeta = 0, r_old unread).
template <int A, bool Variable, bool UseOld, bool Rotating>
inline void rk_row(const double* const* up, const double* __restrict nup, double* __restrict r, double* __restrict un,
                   const std::ptrdiff_t* s, const double* const* W, const double* const* IW, const double* const* IH,
                   int i0, int i1, int j, int k, std::ptrdiff_t row, double nu, const RkStage& rk) {
  constexpr int B = (A + 1) % 3, C = (A + 2) % 3;
  const double* __restrict ua = up[A];
  const double* __restrict ub = up[B];
  const double* __restrict uc = up[C];
  const std::ptrdiff_t sa = s[A], sb = s[B], sc = s[C];
  const double dg = rk.dt_gamma, dz = rk.dt_zeta, push = rk.push;
#pragma omp simd
  for (int i = i0; i < i1; ++i) {
    const int idx[3] = {i, j, k};
    const int ia = idx[A], ib = idx[B], ic = idx[C];
    const kernels::MomentumMetrics m{W[A][ia],      W[A][ia + 1], IW[A][ia], IW[A][ia + 1], IH[A][ia], IW[B][ib],
                                     IH[B][ib - 1], IH[B][ib],    IW[C][ic], IH[C][ic - 1], IH[C][ic]};
    const std::ptrdiff_t o = row + i;
    double v = kernels::convection(ua, ub, uc, o, sa, sb, sc, m);
    if constexpr (Variable)
      v += kernels::diffusion_variable(ua, ub, uc, nup, o, sa, sb, sc, m);
    else
      v += kernels::diffusion_constant(ua, o, sa, sb, sc, m, nu);
    if constexpr (Rotating) v += kernels::coriolis(ub, uc, o, sa, sb, sc, m, rk.coriolis_b, rk.coriolis_c);
    if constexpr (UseOld)
      un[o] = ua[o] + dg * v + push + dz * r[o];
    else
      un[o] = ua[o] + dg * v + push;
    r[o] = v;
  }
}

template <bool Variable, bool UseOld, bool Rotating>
void rk_all_stage(const Block& b, const VelocityField& u, const std::array<Box, 3>& boxes, double nu, const Field* nuf,
                  const std::array<RkStage, 3>& rk, VelocityField& rv, VelocityField& unv) {
  const double* up[3] = {u[0].view().p, u[1].view().p, u[2].view().p};
  const double* nup = nuf ? nuf->view().p : nullptr;
  double* r[3] = {rv[0].view().p, rv[1].view().p, rv[2].view().p};
  double* un[3] = {unv[0].view().p, unv[1].view().p, unv[2].view().p};
  const std::ptrdiff_t s[3] = {1, u[0].stride_j(), u[0].stride_k()};
  const double* W[3] = {b.metrics[0].w(), b.metrics[1].w(), b.metrics[2].w()};
  const double* IW[3] = {b.metrics[0].iw(), b.metrics[1].iw(), b.metrics[2].iw()};
  const double* IH[3] = {b.metrics[0].ih(), b.metrics[1].ih(), b.metrics[2].ih()};
  const int nx = b.n(0);
  const int hx = boxes[0].hi[0];  // nx, or nx - 1 when x is bounded
  for_each_row(b.interior(), [&](int j, int k, int, int) {
    const std::ptrdiff_t row = s[1] * j + s[2] * k;
    rk_row<0, Variable, UseOld, Rotating>(up, nup, r[0], un[0], s, W, IW, IH, 0, hx, j, k, row, nu, rk[0]);
    if (j < boxes[1].hi[1])
      rk_row<1, Variable, UseOld, Rotating>(up, nup, r[1], un[1], s, W, IW, IH, 0, nx, j, k, row, nu, rk[1]);
    if (k < boxes[2].hi[2])
      rk_row<2, Variable, UseOld, Rotating>(up, nup, r[2], un[2], s, W, IW, IH, 0, nx, j, k, row, nu, rk[2]);
  });
}

template <bool Variable, bool Rotating>
void rk_all(const Block& b, const VelocityField& u, const std::array<Box, 3>& boxes, double nu, const Field* nuf,
            const std::array<RkStage, 3>& rk, VelocityField& rv, VelocityField& unv) {
  if (rk[0].dt_zeta != 0.0)
    rk_all_stage<Variable, true, Rotating>(b, u, boxes, nu, nuf, rk, rv, unv);
  else
    rk_all_stage<Variable, false, Rotating>(b, u, boxes, nu, nuf, rk, rv, unv);
}

}  // namespace

void momentum_rk_update_all(const Block& block, const VelocityField& u, const std::array<Box, 3>& boxes, double nu,
                            const Field* nu_field, const std::array<RkStage, 3>& rk, VelocityField& r_old,
                            VelocityField& u_next) {
  bool rotating = false;
  for (const auto& r : rk) rotating = rotating || r.coriolis_b != 0.0 || r.coriolis_c != 0.0;
  if (nu_field && rotating)
    rk_all<true, true>(block, u, boxes, nu, nu_field, rk, r_old, u_next);
  else if (nu_field)
    rk_all<true, false>(block, u, boxes, nu, nu_field, rk, r_old, u_next);
  else if (rotating)
    rk_all<false, true>(block, u, boxes, nu, nu_field, rk, r_old, u_next);
  else
    rk_all<false, false>(block, u, boxes, nu, nu_field, rk, r_old, u_next);
}

}  // namespace fast::flow
