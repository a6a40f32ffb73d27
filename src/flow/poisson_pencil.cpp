#include "flow/poisson_pencil.hpp"

#include <cblas.h>
#include <fftw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <functional>

#include "core/error.hpp"
#include "flow/communicator.hpp"
#include "flow/poisson_axis.hpp"

namespace fast::flow {

namespace pd = poisson_detail;

// Layouts (the transformed direction fastest in each):
//   x-pencil  work_[i + nx (j + ny_l k)]   i all of x, j in y_range_, k in z_range_
//   y-pencil  y_[j + ny (i + nx_y k)]      j all of y, i in xy_range_, k in z_range_
//   z-pencil  z_[k + nz (j + ny_z i)]      k all of z, j in yz_range_, i in xy_range_

// One direction's transform of `lines` contiguous lines of n values, in place.
struct PencilPoisson::Line {
  enum class Kind { fft, dct, eigen } kind = Kind::eigen;
  int n = 0, lines = 0;
  fftw_plan forward_plan = nullptr, inverse_plan = nullptr;
  std::vector<double> forward_matrix, inverse_matrix, out;  // eigen: n x n column-major; n x lines

  Line(const PoissonAxis& axis, double* data, int lines_, std::vector<double>& lambda) : lines(lines_) {
    n = static_cast<int>(axis.widths.size());
    const bool periodic = axis.bc == PoissonBoundary::periodic;
    if (pd::widths_uniform(axis.widths)) {
      kind = periodic ? Kind::fft : Kind::dct;
      lambda = pd::uniform_eigenvalues(n, axis.widths[0], periodic);
      if (lines > 0) {
        const fftw_r2r_kind f = periodic ? FFTW_R2HC : FFTW_REDFT10, b = periodic ? FFTW_HC2R : FFTW_REDFT01;
        pd::fftw_threads_once();
        std::lock_guard lock(pd::fftw_planner_mutex());
        fftw_plan_with_nthreads(1);
        forward_plan = fftw_plan_many_r2r(1, &n, lines, data, nullptr, 1, n, data, nullptr, 1, n, &f, FFTW_ESTIMATE);
        inverse_plan = fftw_plan_many_r2r(1, &n, lines, data, nullptr, 1, n, data, nullptr, 1, n, &b, FFTW_ESTIMATE);
        if (!forward_plan || !inverse_plan)
          throw RuntimeError("pressure solver: FFTW could not plan a pencil transform");
      }
    } else {
      kind = Kind::eigen;
      pd::AxisEigen e = pd::axis_eigen(axis.widths, periodic, false);
      lambda = e.eigenvalues;
      forward_matrix = std::move(e.forward);
      inverse_matrix = std::move(e.inverse);
      out.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(lines));
    }
  }
  ~Line() {
    std::lock_guard lock(pd::fftw_planner_mutex());
    for (fftw_plan p : {forward_plan, inverse_plan})
      if (p) fftw_destroy_plan(p);
  }
  // The factor FFTW's unnormalised forward + inverse pair multiplies by (1 for eigen).
  double norm() const { return kind == Kind::fft ? n : kind == Kind::dct ? 2.0 * n : 1.0; }
  void apply(double* data, bool forward) {
    if (lines == 0) return;
    if (kind != Kind::eigen) {
      fftw_execute(forward ? forward_plan : inverse_plan);
      return;
    }
    // all lines at once: out (n x lines) = M (n x n) * data (n x lines)
    const double* m = forward ? forward_matrix.data() : inverse_matrix.data();
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, lines, n, 1.0, m, n, data, n, 0.0, out.data(), n);
    std::copy(out.begin(), out.end(), data);
  }
  const char* name() const { return kind == Kind::fft ? "fft" : kind == Kind::dct ? "dct" : "eigen"; }
};

// The exchange between two pencil layouts among the ranks of one communicator: this rank sends
// each peer the cells of its own block that fall in the peer's block of the other layout.
// Blocks are boxes of global indices; both sides walk a box in the same order (Transposer::inner).
struct PencilPoisson::Transposer {
  MPI_Comm comm = MPI_COMM_NULL;
  int size = 1, rank = 0;
  std::vector<Box> from_box, to_box;  // per peer: my cells in its block (send), its cells in mine (receive)
  std::vector<int> send_counts, send_displs, recv_counts, recv_displs;  // 0 to and from this rank
  std::vector<double> send, recv;

  ~Transposer() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (comm != MPI_COMM_NULL && !finalized) MPI_Comm_free(&comm);
  }

  static Box intersect(const Box& a, const Box& b) {
    Box c;
    for (int d = 0; d < 3; ++d) {
      c.lo[d] = std::max(a.lo[d], b.lo[d]);
      c.hi[d] = std::max(c.lo[d], std::min(a.hi[d], b.hi[d]));
    }
    return c;
  }
  // mine_a / mine_b: this rank's box in layouts a and b; peer_a(r) / peer_b(r): peer r's
  void setup(const Box& mine_a, const Box& mine_b, const std::function<Box(int)>& peer_a,
             const std::function<Box(int)>& peer_b) {
    from_box.resize(size);
    to_box.resize(size);
    send_counts.assign(size, 0);
    recv_counts.assign(size, 0);
    send_displs.assign(size, 0);
    recv_displs.assign(size, 0);
    int s = 0, r = 0;
    for (int p = 0; p < size; ++p) {
      from_box[p] = intersect(mine_a, peer_b(p));
      to_box[p] = intersect(peer_a(p), mine_b);
      // the own cells go straight across (copy_own), not through the buffers
      send_counts[p] = p == rank ? 0 : static_cast<int>(from_box[p].size());
      recv_counts[p] = p == rank ? 0 : static_cast<int>(to_box[p].size());
      send_displs[p] = s;
      recv_displs[p] = r;
      s += send_counts[p];
      r += recv_counts[p];
    }
    send.resize(static_cast<std::size_t>(s));
    recv.resize(static_cast<std::size_t>(r));
  }
  // The direction walked innermost (the same on both sides of every exchange): the one that is
  // contiguous in the source layout of the forward exchange, so that reads are sequential and the
  // writes of the other layout stride by one pencil line, not by a whole plane.
  int inner = 0;

  // f(idx, count): every run of the box along `inner`, starting at global index idx, in a fixed
  // order of the other two directions (the slower one outer)
  template <class F>
  void walk_runs(const Box& b, F&& f) const {
    if (b.size() == 0) return;
    const int a = inner == 2 ? 1 : 2, c = inner == 0 ? 1 : 0;  // outer, middle
    for (int p = b.lo[a]; p < b.hi[a]; ++p)
      for (int q = b.lo[c]; q < b.hi[c]; ++q) {
        std::array<int, 3> idx{};
        idx[a] = p;
        idx[c] = q;
        idx[inner] = b.lo[inner];
        f(idx, b.hi[inner] - b.lo[inner]);
      }
  }
  // This rank's own cells of box b straight from `in` to `out` (no buffer), in tiles of the inner
  // and middle directions so that both the reads and the strided writes stay in cache.
  template <class InAt, class OutAt>
  void copy_own(const Box& b, const double* in, InAt in_at, double* out, OutAt out_at) const {
    if (b.size() == 0) return;
    constexpr int tile = 16;
    const int a = inner == 2 ? 1 : 2, c = inner == 0 ? 1 : 0;  // outer, middle
    std::array<int, 3> e_in{}, e_mid{};
    e_in[inner] = 1;
    e_mid[c] = 1;
    auto at = [](auto&& f, const std::array<int, 3>& x) { return static_cast<std::ptrdiff_t>(f(x[0], x[1], x[2])); };
    for (int p = b.lo[a]; p < b.hi[a]; ++p) {
      std::array<int, 3> x0{};
      x0[a] = p;
      x0[c] = b.lo[c];
      x0[inner] = b.lo[inner];
      std::array<int, 3> xi = x0, xm = x0;
      xi[inner] += 1;
      xm[c] += 1;
      // offsets are affine in each index within a plane of the box (pure index formulas)
      const std::ptrdiff_t i0 = at(in_at, x0), o0 = at(out_at, x0);
      const std::ptrdiff_t in_t = at(in_at, xi) - i0, in_q = at(in_at, xm) - i0;
      const std::ptrdiff_t out_t = at(out_at, xi) - o0, out_q = at(out_at, xm) - o0;
      const int nq = b.hi[c] - b.lo[c], nt = b.hi[inner] - b.lo[inner];
      for (int qq = 0; qq < nq; qq += tile)
        for (int tt = 0; tt < nt; tt += tile) {
          const int q_end = std::min(nq, qq + tile), t_end = std::min(nt, tt + tile);
          for (int q = qq; q < q_end; ++q) {
            const double* src = in + i0 + q * in_q;
            double* dst = out + o0 + q * out_q;
            for (int t = tt; t < t_end; ++t) dst[t * out_t] = src[t * in_t];
          }
        }
    }
  }

  // forward: layout a -> b; otherwise b -> a (the same boxes, the roles swapped). in_at / out_at:
  // global (i, j, k) -> offset in the layout of `in` / `out`; in_step / out_step: the offset of
  // one step along `inner` there. The rank's own cells go straight across (copy_own).
  template <class InAt, class OutAt>
  void run(const double* in, InAt in_at, std::size_t in_step, double* out, OutAt out_at, std::size_t out_step,
           bool forward) {
    const auto& pack_box = forward ? from_box : to_box;
    const auto& unpack_box = forward ? to_box : from_box;
    const auto& sc = forward ? send_counts : recv_counts;
    const auto& sd = forward ? send_displs : recv_displs;
    const auto& rc = forward ? recv_counts : send_counts;
    const auto& rd = forward ? recv_displs : send_displs;
    std::vector<double>& sb = forward ? send : recv;
    std::vector<double>& rb = forward ? recv : send;
    copy_own(pack_box[static_cast<std::size_t>(rank)], in, in_at, out, out_at);
    if (size == 1) return;
    for (int p = 0; p < size; ++p) {
      if (p == rank) continue;
      double* o = sb.data() + sd[p];
      walk_runs(pack_box[p], [&](const std::array<int, 3>& x, int count) {
        const double* src = in + in_at(x[0], x[1], x[2]);
        for (int t = 0; t < count; ++t) *o++ = src[t * in_step];
      });
    }
    MPI_Alltoallv(sb.data(), sc.data(), sd.data(), MPI_DOUBLE, rb.data(), rc.data(), rd.data(), MPI_DOUBLE, comm);
    for (int p = 0; p < size; ++p) {
      if (p == rank) continue;
      const double* o = rb.data() + rd[p];
      walk_runs(unpack_box[p], [&](const std::array<int, 3>& x, int count) {
        double* dst = out + out_at(x[0], x[1], x[2]);
        for (int t = 0; t < count; ++t) dst[t * out_step] = *o++;
      });
    }
  }
  // Doubles sent to other ranks in one run().
  std::size_t sent(bool forward) const {
    std::size_t b = 0;
    for (int p = 0; p < size; ++p)
      if (p != rank) b += static_cast<std::size_t>(forward ? send_counts[p] : recv_counts[p]);
    return b;
  }
};

PencilPoisson::PencilPoisson(const std::array<PoissonAxis, 3>& axes, const Block& block) : block_(block) {
  for (int d = 0; d < 3; ++d) {
    n_[d] = static_cast<int>(axes[d].widths.size());
    if (n_[d] != block.global[d])
      throw RuntimeError(fmt::format("pressure solver: {} cells along direction {} but the block's grid has {}", n_[d],
                                     d, block.global[d]));
  }
  const int py = block.ranks[1], pz = block.ranks[2], cy = block.coords[1], cz = block.coords[2];
  y_range_ = {block.offset[1], block.local[1]};
  z_range_ = {block.offset[2], block.local[2]};
  xy_range_ = split_range(n_[0], py, cy);  // x on the y- and z-pencils: split the way y was
  yz_range_ = split_range(n_[1], pz, cz);  // y on the z-pencil: split the way z was
  work_.assign(static_cast<std::size_t>(n_[0]) * y_range_[1] * z_range_[1], 0.0);  // the x-pencil
  y_.assign(static_cast<std::size_t>(n_[1]) * xy_range_[1] * z_range_[1], 0.0);
  z_.assign(static_cast<std::size_t>(n_[2]) * yz_range_[1] * xy_range_[1], 0.0);
  line_[0] = std::make_unique<Line>(axes[0], work_.data(), y_range_[1] * z_range_[1], lambda_[0]);
  line_[1] = std::make_unique<Line>(axes[1], y_.data(), xy_range_[1] * z_range_[1], lambda_[1]);
  line_[2] = std::make_unique<Line>(axes[2], z_.data(), yz_range_[1] * xy_range_[1], lambda_[2]);
  scale_ = 1.0 / (line_[0]->norm() * line_[1]->norm() * line_[2]->norm());

  // the row (same z range: x <-> y) and column (same x range: y <-> z) communicators
  xy_ = std::make_unique<Transposer>();
  yz_ = std::make_unique<Transposer>();
  xy_->inner = 0;
  yz_->inner = 1;
  if (const Communicator* c = block.reducer.communicator(); c && c->size > 1) {
    MPI_Comm_split(c->comm, cz, cy, &xy_->comm);
    MPI_Comm_split(c->comm, cy, cz, &yz_->comm);
    MPI_Comm_size(xy_->comm, &xy_->size);
    MPI_Comm_rank(xy_->comm, &xy_->rank);
    MPI_Comm_size(yz_->comm, &yz_->size);
    MPI_Comm_rank(yz_->comm, &yz_->rank);
  }
  const auto box = [](std::array<int, 2> x, std::array<int, 2> y, std::array<int, 2> z) {
    return Box{{x[0], y[0], z[0]}, {x[0] + x[1], y[0] + y[1], z[0] + z[1]}};
  };
  const std::array<int, 2> all_x{0, n_[0]}, all_y{0, n_[1]}, all_z{0, n_[2]};
  // row peers differ in cy (their y range on the x-pencil, x range on the y-pencil)
  xy_->setup(
      box(all_x, y_range_, z_range_), box(xy_range_, all_y, z_range_),
      [&](int r) { return box(all_x, split_range(n_[1], py, r), z_range_); },
      [&](int r) { return box(split_range(n_[0], py, r), all_y, z_range_); });
  // column peers differ in cz (their z range on the y-pencil, y range on the z-pencil)
  yz_->setup(
      box(xy_range_, all_y, z_range_), box(xy_range_, yz_range_, all_z),
      [&](int r) { return box(xy_range_, all_y, split_range(n_[2], pz, r)); },
      [&](int r) { return box(xy_range_, split_range(n_[1], pz, r), all_z); });
  bytes_sent_ = (xy_->sent(true) + yz_->sent(true) + xy_->sent(false) + yz_->sent(false)) * sizeof(double);
}

PencilPoisson::~PencilPoisson() = default;

std::string PencilPoisson::method() const {
  return fmt::format("pencils {} x {} (x whole, then y, then z): x {}, y {}, z {}, diagonal solve", block_.ranks[1],
                     block_.ranks[2], line_[0]->name(), line_[1]->name(), line_[2]->name());
}

void PencilPoisson::solve(std::span<double> f) {
  if (f.size() != work_.size())
    throw RuntimeError(fmt::format("pressure solver: {} values given for a pencil of {}", f.size(), work_.size()));
  const int nx = n_[0], ny = n_[1], nz = n_[2];
  const int y0 = y_range_[0], nyl = y_range_[1], z0 = z_range_[0];
  const int x0y = xy_range_[0], nxy = xy_range_[1], y0z = yz_range_[0], nyz = yz_range_[1];
  const auto at_x = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(nx) * ((j - y0) + static_cast<std::size_t>(nyl) * (k - z0));
  };
  const auto at_y = [&](int i, int j, int k) {
    return static_cast<std::size_t>(j) +
           static_cast<std::size_t>(ny) * ((i - x0y) + static_cast<std::size_t>(nxy) * (k - z0));
  };
  const auto at_z = [&](int i, int j, int k) {
    return static_cast<std::size_t>(k) +
           static_cast<std::size_t>(nz) * ((j - y0z) + static_cast<std::size_t>(nyz) * (i - x0y));
  };
  // steps along x in the x- and y-pencils (the x<->y exchange walks x), along y in the y- and
  // z-pencils (the y<->z exchange walks y)
  const std::size_t x_in_y = static_cast<std::size_t>(ny), y_in_z = static_cast<std::size_t>(nz);
  // the x-pencil is the workspace (the x transforms are planned on it): no copy when f is it
  double* x = work_.data();
  if (f.data() != x) std::copy(f.begin(), f.end(), x);
  line_[0]->apply(x, true);
  xy_->run(x, at_x, 1, y_.data(), at_y, x_in_y, true);
  line_[1]->apply(y_.data(), true);
  yz_->run(y_.data(), at_y, 1, z_.data(), at_z, y_in_z, true);
  line_[2]->apply(z_.data(), true);
  // the diagonal solve; the zero mode (lambda = 0 in all three) carries the mean: set to zero
  for (int i = 0; i < nxy; ++i)
    for (int j = 0; j < nyz; ++j) {
      const double lxy = lambda_[0][x0y + i] + lambda_[1][y0z + j];
      double* line = z_.data() + static_cast<std::size_t>(nz) * (j + static_cast<std::size_t>(nyz) * i);
      for (int k = 0; k < nz; ++k) {
        const double l = lxy + lambda_[2][k];
        line[k] = l != 0.0 ? scale_ * line[k] / l : 0.0;
      }
    }
  line_[2]->apply(z_.data(), false);
  yz_->run(z_.data(), at_z, y_in_z, y_.data(), at_y, 1, false);
  line_[1]->apply(y_.data(), false);
  xy_->run(y_.data(), at_y, x_in_y, x, at_x, 1, false);
  line_[0]->apply(x, false);
  if (f.data() != x) std::copy(work_.begin(), work_.end(), f.begin());
}

}  // namespace fast::flow
