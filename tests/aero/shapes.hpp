#pragma once
// Test helpers: simple closed bodies in body axes, a configuration file for them, and a fake flow
// solver that behaves like fast-flow on a case folder written by the aero module.
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "mesh/mesh_io.hpp"
#include "mesh/triangle_mesh.hpp"

namespace aero_test {

// Closed ellipsoid with semi-axes (a, b, c) along body x, y, z, centred at `centre`, outward CCW.
inline fast::mesh::TriangleMesh<fast::frame::Body> ellipsoid(double a, double b, double c, int n_theta = 16,
                                                             int n_phi = 24,
                                                             Eigen::Vector3d centre = Eigen::Vector3d::Zero(),
                                                             const std::string& tag = "manikin") {
  fast::mesh::TriangleMesh<fast::frame::Body> m;
  const double pi = std::numbers::pi;
  m.vertices.push_back(centre + Eigen::Vector3d(0, 0, c));  // north pole
  for (int i = 1; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) {
      const double th = pi * i / n_theta, ph = 2 * pi * j / n_phi;
      m.vertices.push_back(
          centre + Eigen::Vector3d(a * std::sin(th) * std::cos(ph), b * std::sin(th) * std::sin(ph), c * std::cos(th)));
    }
  m.vertices.push_back(centre + Eigen::Vector3d(0, 0, -c));  // south pole
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * n_phi + (j % n_phi); };
  const int t = m.tag_index(tag);
  for (int j = 0; j < n_phi; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < n_theta - 1; ++i)
    for (int j = 0; j < n_phi; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < n_phi; ++j) m.triangles.push_back({south, ring(n_theta - 1, j + 1), ring(n_theta - 1, j)});
  m.tags.assign(m.triangles.size(), t);
  return m;
}

// A configuration file in `dir`: an ellipsoid "manikin" (1.8 x 0.7 x 0.3 m) and a small "container"
// ellipsoid on its back (−z_b side), 80 kg.
inline std::filesystem::path write_configuration(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  fast::mesh::write_stl(dir / "body.stl", ellipsoid(0.9, 0.35, 0.15));
  fast::mesh::write_stl(dir / "container.stl",
                        ellipsoid(0.25, 0.18, 0.08, 8, 12, Eigen::Vector3d(0.1, 0, -0.2), "container"));
  std::ofstream f(dir / "configuration.toml");
  f << "name = \"ellipsoid\"\n"
       "[reference]\narea_m2 = 0.6\nlength_m = 1.8\nspan_m = 0.7\n"
       "[mass]\nmass_kg = 80.0\ninertia_kg_m2 = [[2.5, 0, 0], [0, 12.0, 0], [0, 0, 13.0]]\n"
       "[[part]]\nname = \"manikin\"\nmesh = \"body.stl\"\n"
       "[[part]]\nname = \"container\"\nmesh = \"container.stl\"\n";
  return dir / "configuration.toml";
}

// A fake `fast-flow CASE -o OUT`: reads the inflow vector and density of the case and the reference
// area of aero_run.json (q = ½ρV²), and writes OUT/forces.csv with a pure drag force F = q S C_D0 (1 + 0.5 e^{-t/0.05})
// along the inflow (plus a 20 Hz wobble of 1 % of qS across it) for 0 <= t <= 1 s, OUT/history.csv and
// OUT/summary.json. FAKE_SLEEP (s) delays it (and SIGTERM then exits 143 as an interrupted solver
// would); FAKE_FAIL makes runs whose folder name contains it fail with exit code 3.
inline std::filesystem::path write_fake_solver(const std::filesystem::path& dir, double cd0) {
  std::filesystem::create_directories(dir);
  const auto path = dir / "fake-flow";
  std::ofstream f(path);
  f << "#!/bin/sh\n"
       "case_file=\"$1\"; out=\"$3\"\n"
       "mkdir -p \"$out\"\n"
       "here=$(basename \"$PWD\")\n"
       "echo \"fake-flow in $here\"\n"
       "if [ -n \"$FAKE_FAIL\" ]; then case \"$here\" in *\"$FAKE_FAIL\"*) echo \"error: fake failure in $here\" >&2; "
       "exit 3;; esac; fi\n"
       "trap 'echo \"stopped: checkpoint written\"; exit 143' TERM\n"
       "if [ -n \"$FAKE_SLEEP\" ]; then sleep \"$FAKE_SLEEP\" & wait $!; fi\n"
       "S=$(sed -n 's/.*\"area_m2\": *\\([0-9.eE+-]*\\).*/\\1/p' aero_run.json)\n"
       "awk -v cd0="
    << cd0
    << " -v out=\"$out\" -v S=\"$S\" '\n"
       "/^x_min/ { s=$0; sub(/.*velocity_m_s = \\[/, \"\", s); sub(/\\].*/, \"\", s); split(s, u, \",\"); }\n"
       "/^density_kg_m3/ { rho=$3 }\n"
       "END { V=sqrt(u[1]^2+u[2]^2+u[3]^2); q=0.5*rho*V*V; f=out \"/forces.csv\"; h=out \"/history.csv\";\n"
       "  print \"t,total_Fx,total_Fy,total_Fz,total_Mx,total_My,total_Mz\" > f; print \"step,t,dt\" > h;\n"
       "  for (k=0; k<=1000; k++) { t=k*0.001; a=q*S*cd0*(1+0.5*exp(-t/0.05))/V; "
       "w=0.01*q*S*sin(2*3.14159265358979*20*t);\n"
       "    printf \"%.17g,%.17g,%.17g,%.17g,0,0,0\\n\", t, a*u[1], a*u[2], a*u[3]+w > f; printf "
       "\"%d,%.17g,0.001\\n\", k, t > h } }'"
       " \"$case_file\"\n"
       "echo '{\"version\": \"fake-flow 1.0\", \"cells\": 1}' > \"$out/summary.json\"\n";
  f.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                         std::filesystem::perms::group_exec);
  return path;
}

// A fake `fast-flow CASE -o OUT` whose body-axis coefficients follow a known model with a trim:
//   C_X = 0, C_Y = 0, C_Z = −cz0, C_l = C_n = 0, C_m = −cm_slope_per_deg · (α − trim_alpha_deg)
// (α of the run in degrees, read from aero_run.json). So C_L = −C_Z cos α = cz0 cos α,
// C_D = −C_Z sin α = cz0 sin α, the trim is at trim_alpha_deg (statically stable), the resultant
// aerodynamic force is cz0 q S, hence the terminal speed √(2 m g / (ρ S cz0)), and
// γ0 = −90° + atan(C_L/C_D) = α0 − 180°, Θ0 = α0 + γ0 = 2 α0 − 180°. Forces and moments (about the
// cg) are turned into CFD axes with the run's body_to_cfd matrix, with a start-up transient
// (1 + 0.5 e^{−t/0.05}) and a 20 Hz wobble of 0.1 % of q S, for 0 <= t <= 1 s.
inline std::filesystem::path write_fake_trim_solver(const std::filesystem::path& dir, double cz0, double trim_alpha_deg,
                                                    double cm_slope_per_deg) {
  std::filesystem::create_directories(dir);
  const auto path = dir / "fake-trim-flow";
  std::ofstream f(path);
  f << "#!/bin/sh\n"
       "out=\"$3\"\n"
       "mkdir -p \"$out\"\n"
       "J=$(tr -d ' \\n' < aero_run.json)\n"
       "get() { echo \"$J\" | sed \"s/.*\\\"$1\\\":\\([^,}]*\\).*/\\1/\"; }\n"
       "R=$(echo \"$J\" | sed "
       "'s/.*\"body_to_cfd\":\\[\\[\\([^]]*\\)\\],\\[\\([^]]*\\)\\],\\[\\([^]]*\\)\\]\\].*/\\1,\\2,\\3/')\n"
       "awk -v out=\"$out\" -v R=\"$R\" -v a=\"$(get alpha_deg)\" -v V=\"$(get airspeed_m_s)\" -v rho=\"$(get "
       "density_kg_m3)\" "
       "-v S=\"$(get area_m2)\" -v c=\"$(get length_m)\" -v cz0="
    << cz0 << " -v a0=" << trim_alpha_deg << " -v k=" << cm_slope_per_deg
    << " 'BEGIN { split(R, r, \",\"); q=0.5*rho*V*V;\n"
       "  fb[1]=0; fb[2]=0; fb[3]=-cz0*q*S; mb[1]=0; mb[2]=-k*(a-a0)*q*S*c; mb[3]=0;\n"
       "  for (i=1; i<=3; i++) { fc[i]=0; mc[i]=0; for (j=1; j<=3; j++) { fc[i]+=r[3*(i-1)+j]*fb[j]; "
       "mc[i]+=r[3*(i-1)+j]*mb[j] } }\n"
       "  f=out \"/forces.csv\"; h=out \"/history.csv\";\n"
       "  print \"t,total_Fx,total_Fy,total_Fz,total_Mx,total_My,total_Mz\" > f; print \"step,t,dt\" > h;\n"
       "  for (n=0; n<=1000; n++) { t=n*0.001; g=1+0.5*exp(-t/0.05); w=0.001*q*S*sin(2*3.14159265358979*20*t);\n"
       "    printf \"%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\\n\", t, g*fc[1]+w, g*fc[2], g*fc[3], g*mc[1], g*mc[2], "
       "g*mc[3] > f;\n"
       "    printf \"%d,%.17g,0.001\\n\", n, t > h } }'\n"
       "echo '{\"version\": \"fake-trim-flow 1.0\", \"cells\": 1}' > \"$out/summary.json\"\n";
  f.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                         std::filesystem::perms::group_exec);
  return path;
}

// The same known model with rate derivatives: a run's non-dimensional rates (p̂, q̂, r̂) = "rate_hat" of
// aero_run.json (0 when absent) add, in the order of the dynamics' [rates] keys
// (CXq, CZq, Cmq, CYp, CYr, Clp, Clr, Cnp, Cnr):
//   C_X += CXq q̂, C_Z += CZq q̂, C_m += Cmq q̂, C_Y += CYp p̂ + CYr r̂, C_l += Clp p̂ + Clr r̂,
//   C_n += Cnp p̂ + Cnr r̂
// (rolling and yawing moments q S b C, pitching q S c C), and a 20 Hz wobble of 0.1 % of q S on every
// force and moment so that each run's averages carry a standard error.
inline std::filesystem::path write_fake_rate_solver(const std::filesystem::path& dir, double cz0, double trim_alpha_deg,
                                                    double cm_slope_per_deg, const std::array<double, 9>& d) {
  std::filesystem::create_directories(dir);
  const auto path = dir / "fake-rate-flow";
  std::ofstream f(path);
  f.precision(17);
  f << "#!/bin/sh\n"
       "out=\"$3\"\n"
       "mkdir -p \"$out\"\n"
       "J=$(tr -d ' \\n' < aero_run.json)\n"
       "get() { echo \"$J\" | sed \"s/.*\\\"$1\\\":\\([^,}]*\\).*/\\1/\"; }\n"
       "R=$(echo \"$J\" | sed "
       "'s/.*\"body_to_cfd\":\\[\\[\\([^]]*\\)\\],\\[\\([^]]*\\)\\],\\[\\([^]]*\\)\\]\\].*/\\1,\\2,\\3/')\n"
       "H=0,0,0\n"
       "case \"$J\" in *rate_hat*) H=$(echo \"$J\" | sed 's/.*\"rate_hat\":\\[\\([^]]*\\)\\].*/\\1/');; esac\n"
       "awk -v out=\"$out\" -v R=\"$R\" -v H=\"$H\" -v a=\"$(get alpha_deg)\" -v V=\"$(get airspeed_m_s)\" "
       "-v rho=\"$(get density_kg_m3)\" -v S=\"$(get area_m2)\" -v c=\"$(get length_m)\" -v b=\"$(get span_m)\" -v cz0="
    << cz0 << " -v a0=" << trim_alpha_deg << " -v k=" << cm_slope_per_deg << " -v D=\"";
  for (std::size_t i = 0; i < 9; ++i) f << (i ? "," : "") << d[i];
  f << "\" 'BEGIN { split(R, r, \",\"); split(H, h, \",\"); split(D, d, \",\"); q=0.5*rho*V*V;\n"
       "  p=h[1]; qh=h[2]; rr=h[3];\n"
       "  C[1]=d[1]*qh; C[2]=d[4]*p+d[5]*rr; C[3]=-cz0+d[2]*qh;\n"
       "  C[4]=d[6]*p+d[7]*rr; C[5]=-k*(a-a0)+d[3]*qh; C[6]=d[8]*p+d[9]*rr;\n"
       "  fb[1]=C[1]*q*S; fb[2]=C[2]*q*S; fb[3]=C[3]*q*S; mb[1]=C[4]*q*S*b; mb[2]=C[5]*q*S*c; mb[3]=C[6]*q*S*b;\n"
       "  for (i=1; i<=3; i++) { fc[i]=0; mc[i]=0; for (j=1; j<=3; j++) { fc[i]+=r[3*(i-1)+j]*fb[j]; "
       "mc[i]+=r[3*(i-1)+j]*mb[j] } }\n"
       "  f=out \"/forces.csv\"; hh=out \"/history.csv\";\n"
       "  print \"t,total_Fx,total_Fy,total_Fz,total_Mx,total_My,total_Mz\" > f; print \"step,t,dt\" > hh;\n"
       "  for (n=0; n<=1000; n++) { t=n*0.001; g=1+0.5*exp(-t/0.05); w=0.001*q*S*sin(2*3.14159265358979*20*t);\n"
       "    printf \"%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\\n\", t, g*fc[1]+w, g*fc[2]+w, g*fc[3]+w, g*mc[1]+w, "
       "g*mc[2]+w, g*mc[3]+w > f;\n"
       "    printf \"%d,%.17g,0.001\\n\", n, t > hh } }'\n"
       "echo '{\"version\": \"fake-rate-flow 1.0\", \"cells\": 1}' > \"$out/summary.json\"\n";
  f.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                                         std::filesystem::perms::group_exec);
  return path;
}

// A fresh scratch folder under the build's temporary directory.
inline std::filesystem::path scratch(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("fast-aero-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// A scratch workspace for a wind-tunnel test: its database path, the configuration above and the
// fake solver with drag coefficient cd0.
struct Workspace {
  std::filesystem::path dir, db, config, solver;
};
inline Workspace workspace(const std::string& name, double cd0) {
  Workspace w;
  w.dir = scratch(name);
  w.db = w.dir / "fast.db";
  w.config = write_configuration(w.dir / "config");
  w.solver = write_fake_solver(w.dir / "bin", cd0);
  return w;
}

}  // namespace aero_test
