#include "flow/case.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>

#include "core/error.hpp"

namespace fast::flow {

namespace {

const char* axis_name(int d) {
  return d == 0 ? "x" : d == 1 ? "y" : "z";
}

AxisSpec read_axis_spec(const Section& s) {
  AxisSpec a;
  const std::string kind = s.text("type", {.def = "uniform", .choices = {"uniform", "coordinates", "clustered"}});
  if (kind == "coordinates") {
    a.kind = AxisSpec::Kind::coordinates;
    a.faces = s.reals("faces_m");
    return a;
  }
  a.min = s.real("min_m");
  a.max = s.real("max_m");
  if (kind == "uniform") {
    a.kind = AxisSpec::Kind::uniform;
    a.cells = static_cast<int>(s.integer("cells", {.min = 1, .max = 1 << 20}));
    return a;
  }
  a.kind = AxisSpec::Kind::clustered;
  a.refine_min = s.real("refine_min_m");
  a.refine_max = s.real("refine_max_m");
  a.spacing = s.real("spacing_m", {.min = 0.0, .min_open = true});
  a.growth = s.real("growth", {.def = 1.05, .min = 1.0, .max = 2.0});
  a.max_spacing = s.real("max_spacing_m", {.def = 0.0, .min = 0.0});
  return a;
}

BoundarySet read_boundaries(const Section& b) {
  BoundarySet set;
  for (int f = 0; f < 6; ++f) {
    const char* name = BoundarySet::face_name(f);
    Section s = b.section(name, Required::yes);
    const std::string t = s.text("type", {.choices = {"periodic", "inflow", "outflow", "free_slip", "wall"}});
    FaceBoundary& fb = set.faces[f];
    fb.type = t == "periodic"    ? BoundaryType::periodic
              : t == "inflow"    ? BoundaryType::inflow
              : t == "outflow"   ? BoundaryType::outflow
              : t == "free_slip" ? BoundaryType::free_slip
                                 : BoundaryType::wall;
    if (fb.type == BoundaryType::inflow) {
      auto v = s.reals("velocity_m_s", 3);
      fb.velocity = {v[0], v[1], v[2]};
    } else if (fb.type == BoundaryType::wall) {
      auto v = s.reals("velocity_m_s", 3, {}, std::vector<double>{0, 0, 0});
      fb.velocity = {v[0], v[1], v[2]};
      if (v[f / 2] != 0.0)
        s.fail("velocity_m_s", fmt::format("a tangential wall velocity (component {} = 0)", axis_name(f / 2)),
               "a wall does not move through itself");
    }
  }
  // periodic on both faces of a direction or on neither
  for (int d = 0; d < 3; ++d) {
    const bool lo = set.faces[2 * d].type == BoundaryType::periodic;
    const bool hi = set.faces[2 * d + 1].type == BoundaryType::periodic;
    if (lo != hi) {
      Section s = b.section(BoundarySet::face_name(lo ? 2 * d + 1 : 2 * d));
      s.fail("type", "\"periodic\" (the opposite face is periodic: both faces of a direction or neither)",
             "inconsistent boundary conditions");
    }
  }
  return set;
}

// [frame]: rotation_rad_s = [p, q, r] (CFD axes), center_m = [x, y, z] (flow/rotating_frame.hpp),
// checked against the boundaries and the domain.
RotatingFrame read_frame(const Section& s, const BoundarySet& bc, const Grid& g) {
  RotatingFrame f;
  if (!s.present()) return f;
  const auto om = s.reals("rotation_rad_s", 3);
  const auto c = s.reals("center_m", 3);
  f.rotation = {om[0], om[1], om[2]};
  f.center = {c[0], c[1], c[2]};
  const auto domain = fmt::format("[{}, {}] x [{}, {}] x [{}, {}] m", g.axes[0].min(), g.axes[0].max(), g.axes[1].min(),
                                  g.axes[1].max(), g.axes[2].min(), g.axes[2].max());
  for (int d = 0; d < 3; ++d)
    if (!(f.center[d] >= g.axes[d].min() && f.center[d] <= g.axes[d].max()))
      s.fail("center_m", fmt::format("a point inside the domain {}", domain),
             fmt::format("{} = {} m is outside", axis_name(d), f.center[d]));
  if (!f.active()) return f;
  for (int d = 0; d < 3; ++d)
    if (bc.periodic(d) && (f.rotation[(d + 1) % 3] != 0.0 || f.rotation[(d + 2) % 3] != 0.0))
      s.fail("rotation_rad_s", fmt::format("a rotation about {} only (the periodic direction)", axis_name(d)),
             "the far field of a rotation about another axis is not periodic");
  bool closed = true;
  for (int face = 0; face < 6; ++face) {
    const auto t = bc.faces[face].type;
    if (t != BoundaryType::wall && t != BoundaryType::free_slip && t != BoundaryType::periodic) closed = false;
  }
  if (!bc.has_inflow() && !closed)
    s.fail("rotation_rad_s",
           "an inflow face (the far field V∞ − Ω × r enters there), or a box closed by walls turning with the frame",
           "no inflow face");
  const Vec3d v = bc.free_stream();
  for (int face = 0; face < 6; ++face)
    if (bc.faces[face].type == BoundaryType::inflow && bc.faces[face].velocity != v)
      s.fail("rotation_rad_s", "inflow faces of one free stream V∞ (the same velocity_m_s on each)",
             fmt::format("boundary.{} differs from the first inflow face", BoundarySet::face_name(face)));
  // on a face the free stream enters (its inward component at least |V∞|/√3: the faces across the
  // stream, not those it runs along at a small angle), the inward speed (V∞ − Ω × r)·n is linear:
  // its least value is at a corner; it must stay positive there, which bounds |Ω| about this axis
  const double v_norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int face = 0; face < 6; ++face) {
    if (bc.faces[face].type != BoundaryType::inflow) continue;
    const int d = face / 2, side = face % 2;
    const double inward = side == 0 ? 1.0 : -1.0;
    if (!(v[d] * inward >= v_norm / std::sqrt(3.0)) || v_norm == 0.0) continue;
    const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
    double worst = 1e300, limit = 1e300;
    Vec3d at{};
    for (int corner = 0; corner < 4; ++corner) {
      Vec3d x{};
      x[d] = side == 0 ? g.axes[d].min() : g.axes[d].max();
      x[d1] = corner & 1 ? g.axes[d1].max() : g.axes[d1].min();
      x[d2] = corner & 2 ? g.axes[d2].max() : g.axes[d2].min();
      const double turn = f.rotation_velocity(x)[d] * inward;  // inward speed taken away by the rotation
      const double speed = v[d] * inward - turn;
      if (speed < worst) worst = speed, at = x;
      if (turn > 0.0) limit = std::min(limit, v[d] * inward / turn);
    }
    if (worst <= 0.0) {
      double norm = 0.0;
      for (double w : f.rotation) norm += w * w;
      s.fail("rotation_rad_s",
             fmt::format("|Ω| below {:.4g} rad/s about this axis (the far field reverses on inflow face {} beyond it)",
                         limit * std::sqrt(norm), BoundarySet::face_name(face)),
             fmt::format("inward speed {:.3g} m/s at ({:.3g}, {:.3g}, {:.3g}) m", worst, at[0], at[1], at[2]));
    }
  }
  return f;
}

InitialCondition read_initial(const Section& s) {
  InitialCondition ic;
  const std::string kind = s.text("type", {.def = "uniform", .choices = {"uniform", "taylor_green", "channel"}});
  if (kind == "uniform") {
    auto v = s.reals("velocity_m_s", 3, {}, std::vector<double>{0, 0, 0});
    ic.velocity = {v[0], v[1], v[2]};
  } else if (kind == "channel") {
    ic.kind = InitialCondition::Kind::channel;
    ic.friction_velocity = s.real("friction_velocity_m_s", {.min = 0.0, .min_open = true});
    ic.perturbation = s.real("perturbation", {.def = 1.0, .min = 0.0});
    ic.streak_spacing_plus = s.real("streak_spacing_plus", {.def = 120.0, .min = 0.0, .min_open = true});
  } else {
    ic.kind = InitialCondition::Kind::taylor_green;
    ic.amplitude = s.real("amplitude_m_s", {.def = 1.0});
    ic.length = s.real("length_m", {.def = 1.0, .min = 0.0, .min_open = true});
    ic.dimensions = static_cast<int>(s.integer("dimensions", {.def = 3, .min = 2, .max = 3}));
  }
  ic.noise = s.real("noise_m_s", {.def = 0.0, .min = 0.0});
  ic.seed = static_cast<std::uint64_t>(s.integer("seed", {.def = 12345, .min = 0}));
  return ic;
}

std::vector<Probe> read_probes(const Section& root, const Grid& g) {
  std::vector<Probe> out;
  for (const Section& s : root.sections("probe")) {
    Probe p;
    p.name = s.text("name");
    if (p.name.empty() || p.name.find_first_of("/\\ ") != std::string::npos)
      s.fail("name", "a non-empty name without spaces or slashes (it names probes/<name>.csv)");
    for (const auto& q : out)
      if (q.name == p.name) s.fail("name", "a name used by one probe only");
    std::string where;
    if (s.has("point_m")) {
      auto x = s.reals("point_m", 3);
      p.points.push_back({x[0], x[1], x[2]});
      where = "point_m";
    } else {
      auto a = s.reals("start_m", 3);
      auto b = s.reals("end_m", 3);
      const int n = static_cast<int>(s.integer("points", {.def = 50, .min = 2, .max = 100000}));
      for (int i = 0; i < n; ++i) {
        const double f = static_cast<double>(i) / (n - 1);
        p.points.push_back({a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])});
      }
      where = "start_m";
    }
    for (const auto& x : p.points)
      for (int d = 0; d < 3; ++d)
        if (x[d] < g.axes[d].min() || x[d] > g.axes[d].max())
          s.fail(where,
                 fmt::format("points inside the domain ({} in [{}, {}] m)", axis_name(d), g.axes[d].min(),
                             g.axes[d].max()),
                 "probe outside the domain");
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

std::size_t estimated_solver_bytes(const Grid& g) {
  const double with_ghosts = static_cast<double>(g.n(0) + 2) * (g.n(1) + 2) * (g.n(2) + 2);
  const double interior = static_cast<double>(g.n(0)) * g.n(1) * g.n(2);
  constexpr int fields = 3 * 3 + 3;  // u, rhs, u_next (3 components each); p, nu_eff, nu_t
  constexpr int poisson_arrays = 2;  // workspace and buffer
  return static_cast<std::size_t>((fields * with_ghosts + poisson_arrays * interior) * sizeof(double));
}

std::size_t machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  std::size_t bytes = pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) : 0;
  // a container's limit (cgroup v2), when one is set
  std::ifstream limit("/sys/fs/cgroup/memory.max");
  std::string text;
  if (limit >> text && !text.empty() && text.find_first_not_of("0123456789") == std::string::npos) {
    const std::size_t l = std::stoull(text);
    if (l > 0 && (bytes == 0 || l < bytes)) bytes = l;
  }
  return bytes;
}

FlowCase read_case(const Config& cfg) {
  FlowCase c;
  const Section root = cfg.root();
  c.name = root.section("case").text("name", {.def = "flow"});

  // fluid
  const Section fluid = root.section("fluid", Required::yes);
  c.solver.nu = fluid.real("nu_m2_s", {.min = 0.0});
  c.density = fluid.real("density_kg_m3", {.def = 1.0, .min = 0.0, .min_open = true});
  {
    auto f = fluid.reals("body_force_m_s2", 3, {}, std::vector<double>{0, 0, 0});
    c.solver.body_force = {f[0], f[1], f[2]};
  }

  // boundaries first: the grid axes need to know which are periodic
  c.boundaries = read_boundaries(root.section("boundary", Required::yes));

  // grid
  const Section grid = root.section("grid", Required::yes);
  c.growth_limit = grid.real("growth_limit", {.def = 1.05, .min = 1.0});
  std::array<Axis, 3> axes;
  for (int d = 0; d < 3; ++d) {
    const Section s = grid.section(axis_name(d), Required::yes);
    axes[d] = build_axis(read_axis_spec(s), c.boundaries.periodic(d), s.path());
    const double r = axes[d].max_growth_ratio();
    if (r > c.growth_limit * (1.0 + 1e-9))
      s.fail("type",
             fmt::format("a grid whose neighbouring cells differ by at most grid.growth_limit = {}", c.growth_limit),
             fmt::format("largest growth ratio {:.4f} along {}", r, axis_name(d)));
    if (!c.boundaries.periodic(d) && axes[d].n() < 2) s.fail("type", "at least 2 cells in a bounded direction");
  }
  c.grid = Grid(axes);
  // a grid that cannot fit: refused now, not by std::bad_alloc after "grid: N cells"
  if (const std::size_t need = estimated_solver_bytes(c.grid), have = machine_memory_bytes(); have > 0 && need > have)
    throw InputError(ErrorContext{
        .file = cfg.origin(),
        .key = "grid",
        .value = fmt::format("{} x {} x {} = {} cells", c.grid.n(0), c.grid.n(1), c.grid.n(2), c.grid.cells()),
        .expected = "a grid that fits in this machine's memory",
        .detail =
            fmt::format("the solver needs about {:.1f} GB ({:.0f} bytes per cell), the machine has {:.1f} GB",
                        need / 1e9, static_cast<double>(need) / static_cast<double>(c.grid.cells()), have / 1e9)});

  // mass balance: without an outflow face the prescribed boundary fluxes must cancel
  if (!c.boundaries.has_outflow()) {
    double q = 0.0, area_total = 0.0;
    for (int d = 0; d < 3; ++d) {
      if (c.boundaries.periodic(d)) continue;
      const int d1 = (d + 1) % 3, d2 = (d + 2) % 3;
      const double area = c.grid.axes[d1].length() * c.grid.axes[d2].length();
      area_total += area;
      for (int side = 0; side < 2; ++side) {
        const auto& f = c.boundaries.face(d, side);
        if (f.type == BoundaryType::inflow) q += (side == 0 ? -1.0 : 1.0) * f.velocity[d] * area;
      }
    }
    if (std::abs(q) > 1e-12 * std::max(area_total, 1e-300))
      throw InputError(ErrorContext{.file = cfg.origin(),
                                    .key = "boundary",
                                    .expected = "an outflow face, or inflow faces whose fluxes cancel",
                                    .detail = fmt::format("net inflow {:.6g} m^3/s with no outflow face", -q)});
  }

  c.boundaries.frame = read_frame(root.section("frame"), c.boundaries, c.grid);

  c.initial = read_initial(root.section("initial"));
  if (c.initial.kind == InitialCondition::Kind::channel) {
    const Section s = root.section("initial");
    if (c.boundaries.periodic(1) || !c.boundaries.periodic(0) || !c.boundaries.periodic(2))
      s.fail("type", "\"channel\" with walls in y and periodic x and z",
             "the channel initial condition needs that layout");
    if (!(c.solver.nu > 0.0)) s.fail("type", "\"channel\" with fluid.nu_m2_s > 0 (wall units)");
  }

  // time stepping
  const Section t = root.section("time", Required::yes);
  c.time.end = t.real("end_s", {.min = 0.0, .min_open = true});
  c.time.max_steps = t.integer("max_steps", {.def = 0, .min = 0});
  c.solver.cfl = t.real("cfl", {.def = 0.5, .min = 0.0, .max = 1.7, .min_open = true});
  c.solver.fourier = t.real("fourier", {.def = 0.4, .min = 0.0, .max = 0.6, .min_open = true});
  c.solver.dt = t.optional_real("dt_s", {.min = 0.0, .min_open = true});
  c.solver.dt_max = t.real("dt_max_s", {.def = 1e30, .min = 0.0, .min_open = true});
  c.time.cfl_limit = t.real("cfl_limit", {.def = 1.5, .min = 0.0, .max = 1.73, .min_open = true});
  if (c.solver.dt && *c.solver.dt > c.time.end) t.fail("dt_s", fmt::format("<= time.end_s = {}", c.time.end));

  const Section pr = root.section("pressure");
  c.solver.deterministic_pressure = pr.boolean("deterministic", true);

  // parallel: the x-pencil layout over the MPI ranks, ranks along y and z ([0, 0]: chosen)
  const Section par = root.section("parallel");
  const std::vector<double> pencils = par.reals("pencils", 2, {.min = 0.0}, std::vector<double>{0.0, 0.0});
  for (int a = 0; a < 2; ++a) {
    if (pencils[a] != std::floor(pencils[a]) || pencils[a] > 1e6)
      par.fail("pencils", "two whole numbers of ranks [along y, along z], or [0, 0] to choose");
    c.solver.pencils[a] = static_cast<int>(pencils[a]);
  }

  // output
  const Section o = root.section("output");
  c.output.history_every = o.integer("history_every", {.def = 1, .min = 1});
  c.output.probe_every = o.integer("probe_every", {.def = 0, .min = 0});
  c.output.vtk = o.boolean("vtk", true);
  c.output.vtk_interval = o.real("vtk_interval_s", {.def = 0.0, .min = 0.0});
  c.output.checkpoint_every = o.integer("checkpoint_every", {.def = 0, .min = 0});
  c.output.checkpoint_wall_interval =
      o.real("checkpoint_wall_interval_s", {.def = 1800.0, .min = 0.0, .min_open = true});

  c.probes = read_probes(root, c.grid);

  // later stages read their sections here, one call each, into their own member.
  c.immersed = read_immersed_case(cfg.root(), std::filesystem::path(cfg.origin()).parent_path());
  c.statistics = read_statistics(cfg.root());

  cfg.finish();
  return c;
}

FlowCase read_case_file(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  Config cfg = Config::from_file(file, overrides);
  return read_case(cfg);
}

double reichardt_u_plus(double yp) {
  constexpr double kappa = 0.41;
  return std::log1p(kappa * yp) / kappa + 7.8 * (1.0 - std::exp(-yp / 11.0) - yp / 11.0 * std::exp(-yp / 3.0));
}

std::array<double, 3> channel_initial_velocity(const InitialCondition& ic, double nu, const Grid& g, double x, double y,
                                               double z) {
  constexpr double pi = 3.14159265358979323846;
  const double ut = ic.friction_velocity;
  const double y0 = g.axes[1].min(), y1 = g.axes[1].max();
  const double Lx = g.axes[0].length(), Lz = g.axes[2].length();
  const double yw_lo = std::max(0.0, y - y0), yw_hi = std::max(0.0, y1 - y);
  const double yplus = std::min(yw_lo, yw_hi) * ut / nu;
  const double A = ic.perturbation * ut;
  const double mz = std::max(1.0, std::round(Lz * ut / (nu * ic.streak_spacing_plus)));
  const double mx = std::max(1.0, std::round(Lx * ut / (nu * 400.0)));  // streamwise wavelength ~400 wall units
  const double bz = 2.0 * pi * mz / Lz, ax = 2.0 * pi * mx / Lx;
  // streaks near each wall (shifted by half a wavelength between the walls)
  auto f = [](double yp) {
    const double s = yp / 15.0;
    return s * std::exp(0.5 - 0.5 * s * s);
  };
  const double zs = z - g.axes[2].min();
  double u = ut * reichardt_u_plus(yplus);
  u += A * (f(yw_lo * ut / nu) * std::cos(bz * zs) - f(yw_hi * ut / nu) * std::cos(bz * zs));
  // streamwise vortices from psi = A/bz g(eta) sin(bz z) cos(ax x), eta in [-1, 1]
  const double half = 0.5 * (y1 - y0);
  const double eta = (y - 0.5 * (y0 + y1)) / half;
  const double gy = (1 - eta * eta) * (1 - eta * eta);
  const double dgy = -4.0 * eta * (1 - eta * eta) / half;  // d g / d y
  const double xs = x - g.axes[0].min();
  const double v = A * gy * std::cos(bz * zs) * std::cos(ax * xs);         // d psi / d z
  const double w = -A / bz * dgy * std::sin(bz * zs) * std::cos(ax * xs);  // -d psi / d y
  return {u, v, w};
}

void apply_initial_condition(const InitialCondition& ic, FlowSolver& solver) {
  const Grid& g = solver.grid();
  auto& u = solver.state().u;
  const double nu = solver.settings().nu;
  const Block& b = solver.block();
  const auto mine = [&](int d, int i) { return i >= b.offset[d] && i < b.offset[d] + b.local[d]; };
  // the noise is drawn for every global cell in the same order on every rank (the same field
  // whatever the decomposition); each rank keeps its own cells
  const RotatingFrame& frame = solver.boundaries().frame;
  std::mt19937_64 rng(ic.seed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  for (int k = 0; k < g.n(2); ++k)
    for (int j = 0; j < g.n(1); ++j)
      for (int i = 0; i < g.n(0); ++i) {
        if (!mine(0, i) || !mine(1, j) || !mine(2, k)) {
          if (ic.noise > 0)
            for (int d = 0; d < 3; ++d) (void)noise(rng);
          continue;
        }
        for (int d = 0; d < 3; ++d) {
          // position of the face of component d
          double x[3] = {g.axes[0].centre(i), g.axes[1].centre(j), g.axes[2].centre(k)};
          const int idx[3] = {i, j, k};
          x[d] = g.axes[d].faces[idx[d] + 1];
          double v = 0.0;
          if (ic.kind == InitialCondition::Kind::uniform) {
            // in a rotating frame: a uniform stream of the inertial frame, seen from the turning one
            v = ic.velocity[d] - frame.rotation_velocity({x[0], x[1], x[2]})[d];
          } else if (ic.kind == InitialCondition::Kind::channel) {
            v = channel_initial_velocity(ic, nu, g, x[0], x[1], x[2])[d];
          } else {
            const double L = ic.length, V = ic.amplitude;
            const double cz = ic.dimensions == 3 ? std::cos(x[2] / L) : 1.0;
            if (d == 0) v = V * std::sin(x[0] / L) * std::cos(x[1] / L) * cz;
            if (d == 1) v = -V * std::cos(x[0] / L) * std::sin(x[1] / L) * cz;
          }
          if (ic.noise > 0) v += ic.noise * noise(rng);
          u[d](i - b.offset[0], j - b.offset[1], k - b.offset[2]) = v;
        }
      }
  solver.project_initial();
}

void check_time_step(const FlowCase& c, const FlowSolver& solver) {
  if (!c.solver.dt) return;
  // the limits at the start, with the boundary velocities included
  StepLimits l = solver.limits();
  double umax = 0;
  for (const auto& f : c.boundaries.faces)
    for (double v : f.velocity) umax = std::max(umax, std::abs(v));
  const double dt = *c.solver.dt;
  const double stable_conv = l.convective * (1.73 / c.solver.cfl);  // RK3 limit sqrt(3)
  const double stable_visc = l.viscous * (0.6 / c.solver.fourier);
  double hmin = 1e300;
  for (int d = 0; d < 3; ++d)
    for (double w : c.grid.axes[d].widths()) hmin = std::min(hmin, w);
  const double bc_conv = umax > 0 ? 1.73 * hmin / umax : 1e300;
  if (dt > stable_conv || dt > stable_visc || dt > bc_conv)
    throw InputError(ErrorContext{
        .key = "time.dt_s",
        .value = fmt::format("{}", dt),
        .expected =
            fmt::format("<= {:.4g} s (convective limit {:.4g} s, viscous limit {:.4g} s)",
                        std::min({stable_conv, stable_visc, bc_conv}), std::min(stable_conv, bc_conv), stable_visc),
        .detail = "the fixed time step cannot satisfy the stability limits"});
}

}  // namespace fast::flow
