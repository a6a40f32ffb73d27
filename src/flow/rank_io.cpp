#include "flow/rank_io.hpp"

#include <mpi.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "flow/communicator.hpp"

namespace fast::flow {

RankGroup::RankGroup() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (!initialized || finalized) return;
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
}

bool RankGroup::agree(bool root_value) const {
  if (!several()) return root_value;
  int v = root_value ? 1 : 0;
  MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return v != 0;
}

double RankGroup::broadcast(double root_value) const {
  if (several()) MPI_Bcast(&root_value, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return root_value;
}

std::string RankGroup::broadcast(const std::string& root_value) const {
  if (!several()) return root_value;
  long long n = static_cast<long long>(root_value.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string s = root() ? root_value : std::string(static_cast<std::size_t>(n), '\0');
  if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return s;
}

bool RankGroup::any(bool local) const {
  if (!several()) return local;
  int v = local ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return v != 0;
}

std::string RankGroup::first_error(const std::string& local) const {
  if (!several()) return local;
  int from = local.empty() ? size_ : rank_;
  MPI_Allreduce(MPI_IN_PLACE, &from, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (from == size_) return {};
  long long n = static_cast<long long>(local.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, from, MPI_COMM_WORLD);
  std::string s = rank_ == from ? local : std::string(static_cast<std::size_t>(n), '\0');
  if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, from, MPI_COMM_WORLD);
  return s;
}

void RankGroup::on_root(const std::function<void()>& work) const {
  if (!several()) {
    work();
    return;
  }
  // 0: done, 1: InputError, 2: RuntimeError; the message follows
  int kind = 0;
  std::string message;
  if (root()) {
    try {
      work();
    } catch (const Error& e) {
      kind = e.kind() == Error::Kind::Input ? 1 : 2;
      message = e.what();
    } catch (const std::exception& e) {  // e.g. a filesystem error: a failure at run time
      kind = 2;
      message = e.what();
    }
  }
  MPI_Bcast(&kind, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (kind == 0) return;
  message = broadcast(message);
  if (kind == 1) throw InputError(message);
  throw RuntimeError(message);
}

namespace {

const Communicator& communicator_of(const FlowSolver& s) {
  const Communicator* c = s.block().reducer.communicator();
  if (!c) throw RuntimeError("flow: gather_state/scatter_state of a solver on one rank");
  return *c;
}

// A box in global cell indices (-1 and n the ghost layers of the domain faces) as 6 ints.
struct GlobalBox {
  std::array<int, 3> lo{}, hi{};
  long long size() const { return Box{lo, hi}.size(); }
};

// Every rank's box on rank 0 (empty elsewhere).
std::vector<GlobalBox> boxes_on_root(const Communicator& c, const GlobalBox& mine) {
  int send[6] = {mine.lo[0], mine.lo[1], mine.lo[2], mine.hi[0], mine.hi[1], mine.hi[2]};
  std::vector<int> all(c.rank == 0 ? 6 * static_cast<std::size_t>(c.size) : 0);
  MPI_Gather(send, 6, MPI_INT, all.data(), 6, MPI_INT, 0, c.comm);
  std::vector<GlobalBox> boxes;
  for (int r = 0; c.rank == 0 && r < c.size; ++r) {
    const int* a = all.data() + 6 * r;
    boxes.push_back(GlobalBox{{a[0], a[1], a[2]}, {a[3], a[4], a[5]}});
  }
  return boxes;
}

// The state fields of a solver: u, v, w, p, and ν_t where it has a subgrid model.
std::vector<const Field*> fields_of(const FlowSolver& s) {
  const auto& st = s.state();
  std::vector<const Field*> f{&st.u[0], &st.u[1], &st.u[2], &st.p};
  if (s.eddy_viscosity()) f.push_back(s.eddy_viscosity());
  return f;
}
// The same fields to write into: the state's, and `nu_t` (a work field the caller restores) for ν_t.
std::vector<Field*> fields_of(FlowSolver& s, Field* nu_t) {
  auto& st = s.state();
  std::vector<Field*> f{&st.u[0], &st.u[1], &st.u[2], &st.p};
  if (nu_t) f.push_back(nu_t);
  return f;
}

// Copy box `b` (global indices) of the fields, shifted by -offset to the field's indices, to or
// from `buf` starting at `at` (field slowest, then k, j, i fastest). Returns the new position.
template <bool Pack, class F>
std::size_t copy_box(const std::vector<F*>& fields, const GlobalBox& b, const std::array<int, 3>& offset,
                     std::vector<double>& buf, std::size_t at) {
  for (F* f : fields)
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i, ++at) {
          if constexpr (Pack)
            buf[at] = (*f)(i - offset[0], j - offset[1], k - offset[2]);
          else
            (*f)(i - offset[0], j - offset[1], k - offset[2]) = buf[at];
        }
  return at;
}

// RuntimeError unless that rank 0's whole-grid solver carries the same fields as the ranks'.
void check_same_fields(const FlowSolver& s, const FlowSolver* whole) {
  if (whole && (whole->eddy_viscosity() != nullptr) != (s.eddy_viscosity() != nullptr))
    throw RuntimeError("flow: gather_state/scatter_state between a solver with and one without a subgrid model");
}

// Displacements of the per-rank counts (ints, as MPI wants them).
std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> displ(counts.size(), 0);
  for (std::size_t r = 1; r < counts.size(); ++r) displ[r] = displ[r - 1] + counts[r - 1];
  return displ;
}

}  // namespace

void gather_state(const FlowSolver& s, FlowSolver* whole) {
  const Communicator& c = communicator_of(s);
  const Block& b = s.block();
  if (c.rank == 0 && !whole) throw RuntimeError("flow: gather_state without a whole-grid solver on rank 0");
  // this rank's region: its interior, widened by the ghost layer on every domain face it touches
  GlobalBox mine;
  for (int d = 0; d < 3; ++d) {
    mine.lo[d] = b.offset[d] - (b.domain_face[d][0] ? 1 : 0);
    mine.hi[d] = b.offset[d] + b.local[d] + (b.domain_face[d][1] ? 1 : 0);
  }
  check_same_fields(s, whole);
  const std::vector<GlobalBox> boxes = boxes_on_root(c, mine);
  const auto from = fields_of(s);
  const long long nf = static_cast<long long>(from.size());
  std::vector<double> send(static_cast<std::size_t>(nf * mine.size()));
  copy_box<true>(from, mine, b.offset, send, 0);
  std::vector<int> counts;
  for (const auto& bx : boxes) counts.push_back(static_cast<int>(nf * bx.size()));
  const std::vector<int> displ = displacements(counts);
  std::vector<double> recv(c.rank == 0 ? static_cast<std::size_t>(displ.back() + counts.back()) : 0);
  MPI_Gatherv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, recv.data(), counts.data(), displ.data(),
              MPI_DOUBLE, 0, c.comm);
  if (c.rank != 0) return;
  std::optional<Field> nu_t;
  if (whole->eddy_viscosity()) nu_t.emplace(*whole->eddy_viscosity());
  const auto to = fields_of(*whole, nu_t ? &*nu_t : nullptr);
  for (int r = 0; r < c.size; ++r)
    copy_box<false>(to, boxes[static_cast<std::size_t>(r)], {0, 0, 0}, recv,
                    static_cast<std::size_t>(displ[static_cast<std::size_t>(r)]));
  if (nu_t) whole->restore_eddy_viscosity(*nu_t);
  auto& st = whole->state();
  st.step = s.state().step;
  st.time = s.state().time;
  st.dt = s.state().dt;
}

void scatter_state(const FlowSolver* whole, FlowSolver& s) {
  const Communicator& c = communicator_of(s);
  const Block& b = s.block();
  if (c.rank == 0 && !whole) throw RuntimeError("flow: scatter_state without a whole-grid solver on rank 0");
  // this rank's whole block, one ghost layer on every side
  GlobalBox mine;
  for (int d = 0; d < 3; ++d) {
    mine.lo[d] = b.offset[d] - 1;
    mine.hi[d] = b.offset[d] + b.local[d] + 1;
  }
  check_same_fields(s, whole);
  const std::vector<GlobalBox> boxes = boxes_on_root(c, mine);
  std::optional<Field> nu_t;
  if (s.eddy_viscosity()) nu_t.emplace(b.local, 1);
  const auto to = fields_of(s, nu_t ? &*nu_t : nullptr);
  const long long nf = static_cast<long long>(to.size());
  std::vector<int> counts;
  for (const auto& bx : boxes) counts.push_back(static_cast<int>(nf * bx.size()));
  const std::vector<int> displ = displacements(counts);
  std::vector<double> send(c.rank == 0 ? static_cast<std::size_t>(displ.back() + counts.back()) : 0);
  if (c.rank == 0) {
    const auto from = fields_of(*whole);
    for (int r = 0; r < c.size; ++r)
      copy_box<true>(from, boxes[static_cast<std::size_t>(r)], {0, 0, 0}, send,
                     static_cast<std::size_t>(displ[static_cast<std::size_t>(r)]));
  }
  std::vector<double> recv(static_cast<std::size_t>(nf * mine.size()));
  MPI_Scatterv(send.data(), counts.data(), displ.data(), MPI_DOUBLE, recv.data(), static_cast<int>(recv.size()),
               MPI_DOUBLE, 0, c.comm);
  copy_box<false>(to, mine, b.offset, recv, 0);
  if (nu_t) s.restore_eddy_viscosity(*nu_t);
  // step, time and Δt of rank 0's state
  std::int64_t step = c.rank == 0 ? whole->state().step : 0;
  double times[2] = {c.rank == 0 ? whole->state().time : 0.0, c.rank == 0 ? whole->state().dt : 0.0};
  MPI_Bcast(&step, 1, MPI_INT64_T, 0, c.comm);
  MPI_Bcast(times, 2, MPI_DOUBLE, 0, c.comm);
  auto& st = s.state();
  st.step = step;
  st.time = times[0];
  st.dt = times[1];
}

namespace {

// Copy the moment sums of global box `b` to or from `buf` from `at` (moment slowest, then k, j, i),
// the sums stored over the cells [offset, offset + n) in i-fastest order. Returns the new position.
template <bool Pack, class Sums>
std::size_t copy_sums(Sums& sums, const std::array<int, 3>& offset, const std::array<int, 3>& n, const GlobalBox& b,
                      std::vector<double>& buf, std::size_t at) {
  for (auto& v : sums.sum)
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i, ++at) {
          const std::size_t c = static_cast<std::size_t>(i - offset[0]) +
                                static_cast<std::size_t>(n[0]) *
                                    (static_cast<std::size_t>(j - offset[1]) +
                                     static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(k - offset[2]));
          if constexpr (Pack)
            buf[at] = v[c];
          else
            v[c] = buf[at];
        }
  return at;
}

GlobalBox interior_of(const Block& b) {
  GlobalBox box;
  for (int d = 0; d < 3; ++d) box.lo[d] = b.offset[d], box.hi[d] = b.offset[d] + b.local[d];
  return box;
}

const Communicator& communicator_of(const Block& b) {
  if (!b.reducer.communicator()) throw RuntimeError("flow: gather_statistics/scatter_statistics on one rank");
  return *b.reducer.communicator();
}

}  // namespace

void gather_statistics(const FieldStatistics& mine, const Block& b, FieldStatistics* whole) {
  if (!mine.enabled()) return;
  const Communicator& c = communicator_of(b);
  if (c.rank == 0 && (!whole || !whole->whole()))
    throw RuntimeError("flow: gather_statistics without the whole grid's statistics on rank 0");
  const GlobalBox box = interior_of(b);
  const std::vector<GlobalBox> boxes = boxes_on_root(c, box);
  std::vector<double> send(static_cast<std::size_t>(moment_count * box.size()));
  copy_sums<true>(mine.sums(), b.offset, b.local, box, send, 0);
  std::vector<int> counts;
  for (const auto& bx : boxes) counts.push_back(static_cast<int>(moment_count * bx.size()));
  const std::vector<int> displ = displacements(counts);
  std::vector<double> recv(c.rank == 0 ? static_cast<std::size_t>(displ.back() + counts.back()) : 0);
  MPI_Gatherv(send.data(), static_cast<int>(send.size()), MPI_DOUBLE, recv.data(), counts.data(), displ.data(),
              MPI_DOUBLE, 0, c.comm);
  if (c.rank != 0) return;
  MomentSums& to = whole->sums();
  for (int r = 0; r < c.size; ++r)
    copy_sums<false>(to, {0, 0, 0}, whole->local(), boxes[static_cast<std::size_t>(r)], recv,
                     static_cast<std::size_t>(displ[static_cast<std::size_t>(r)]));
  to.weight = mine.sums().weight;
  to.samples = mine.sums().samples;
  to.last_time = mine.sums().last_time;
  to.started = mine.sums().started;
}

void scatter_statistics(const FieldStatistics* whole, const Block& b, FieldStatistics& mine) {
  if (!mine.enabled()) return;
  const Communicator& c = communicator_of(b);
  if (c.rank == 0 && (!whole || !whole->whole()))
    throw RuntimeError("flow: scatter_statistics without the whole grid's statistics on rank 0");
  const GlobalBox box = interior_of(b);
  const std::vector<GlobalBox> boxes = boxes_on_root(c, box);
  std::vector<int> counts;
  for (const auto& bx : boxes) counts.push_back(static_cast<int>(moment_count * bx.size()));
  const std::vector<int> displ = displacements(counts);
  std::vector<double> send(c.rank == 0 ? static_cast<std::size_t>(displ.back() + counts.back()) : 0);
  if (c.rank == 0)
    for (int r = 0; r < c.size; ++r)
      copy_sums<true>(whole->sums(), {0, 0, 0}, whole->local(), boxes[static_cast<std::size_t>(r)], send,
                      static_cast<std::size_t>(displ[static_cast<std::size_t>(r)]));
  std::vector<double> recv(static_cast<std::size_t>(moment_count * box.size()));
  MPI_Scatterv(send.data(), counts.data(), displ.data(), MPI_DOUBLE, recv.data(), static_cast<int>(recv.size()),
               MPI_DOUBLE, 0, c.comm);
  MomentSums& to = mine.sums();
  copy_sums<false>(to, b.offset, b.local, box, recv, 0);
  double scalars[3] = {0, 0, 0};
  std::int64_t samples = 0;
  if (c.rank == 0) {
    const MomentSums& from = whole->sums();
    scalars[0] = from.weight, scalars[1] = from.last_time, scalars[2] = from.started ? 1.0 : 0.0;
    samples = from.samples;
  }
  MPI_Bcast(scalars, 3, MPI_DOUBLE, 0, c.comm);
  MPI_Bcast(&samples, 1, MPI_INT64_T, 0, c.comm);
  to.weight = scalars[0], to.last_time = scalars[1], to.started = scalars[2] != 0.0, to.samples = samples;
}

}  // namespace fast::flow
