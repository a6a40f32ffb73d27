#pragma once
// The Tests panel of `fast gui`: aero tests of the workspace (src/aero), over JSON. Every number
// comes from the aero, report and dynamics libraries (coefficients, their standard errors, the fits,
// trim, terminal velocity, modes); the page only draws them.
//
// Errors: ApiError (400 bad input, 404 unknown test or run, 409 a test that exists); the library's
// InputError becomes 400 in the server. A refused create writes nothing (create_test checks first).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "gui/jobs.hpp"

namespace fast::manikin {
class ManikinModel;
}

namespace fast::gui::aero_api {

// The back ends a run may use: "local" always; the workspace's fast.toml [run] backend beside it when
// that names a cluster one (slurm, ssh, ssh+slurm). {backends, default, jobs, threads}.
nlohmann::json backends(const std::filesystem::path& db);

// [{name, manikin, runs, done, failed, pending, running, alpha_deg, beta_deg, airspeed_m_s, created_at}]
nlohmann::json list_tests(const std::filesystem::path& db);

// Create a test of `model` (the working manikin; `label` names it in the test record): body
// {name, alpha ("60:120:10" or a list, deg), beta (deg, default "0"), speed_m_s, grid ("coarse",
// "medium", "fine" or cells per body length 2-128), flow_lengths? (run length in body lengths), average_from_s?}.
// The test's JSON (test()).
nlohmann::json create_test(const std::filesystem::path& db, const nlohmann::json& body,
                           const manikin::ManikinModel& model, const std::string& label);

// `fast aero test show --json` of a test; 404 when there is none.
nlohmann::json test(const std::filesystem::path& db, const std::string& name);
// Delete a test and its folder; the list.
nlohmann::json delete_test(const std::filesystem::path& db, const std::string& name);

struct RunRequest {
  std::string name;
  std::string backend = "local";
  int jobs = 1, threads = 1;
  bool rerun_failed = false;
  std::filesystem::path solver;  // the flow solver (local back end)
};
// Check a run request (test exists, back end offered, jobs/threads in range) before a job starts:
// ApiError 400/404.
RunRequest parse_run(const std::filesystem::path& db, const std::string& name, const nlohmann::json& body,
                     const std::filesystem::path& solver);
// The work of a run job: run_test with the job's cancel flag as its stop hook and its progress
// (runs done + the running runs' fraction of their end time) reported to the job; the runs a cancel
// interrupts stay pending (resumable). Result: {succeeded, failed, interrupted, not_started, ...}.
JobResult run(const std::filesystem::path& db, const RunRequest& request, JobContext& job);

// Fit the test's complete runs (order: body {order: 1-4}, default 2), write its HTML report into
// <test folder>/report/ and answer what the panel draws: per coefficient (CX, CZ, Cm, CL, CD) the runs'
// means with standard errors and the fitted curve at each β; trim, terminal velocity, modes, notes,
// and the report's files. 400 when no run is complete.
nlohmann::json analysis(const std::filesystem::path& db, const std::string& name, const nlohmann::json& body);

// A file of the test's report folder: `file` must be a plain name ([A-Za-z0-9_.-], one dot, ending
// .html, .svg, .toml or .csv) of a regular file there (no link); else 404. Bytes and MIME type.
std::pair<std::string, std::string> report_file(const std::filesystem::path& db, const std::string& name,
                                                const std::string& file);

// A slice of one complete run's last flow field (output/fields/*.vtr, or the .pvtr over the per-rank
// pieces of a run on several ranks; raw appended VTK) through the cg, in the plane of the inflow
// (x, z of the CFD axes): {label, time_s, nx, nz, x_m, z_m (cell centres), pressure_pa (nz rows of
// nx), solid (0/1), min, max}. 404 unknown run or no field file.
nlohmann::json flow_slice(const std::filesystem::path& db, const std::string& name, const std::string& label);

// The pressure on the body of one complete run: its surface (output/fields/bodies.vtp, CFD axes, m)
// and, per triangle, the pressure of the first fluid cell of the last field outward along the
// triangle's normal (within 3 cells; null when none): {label, file, time_s, triangles, positions_m,
// indices, pressure_pa, unsampled, min, max, dynamic_pressure_pa}. 404 unknown run or no field.
nlohmann::json surface_pressure(const std::filesystem::path& db, const std::string& name, const std::string& label);

}  // namespace fast::gui::aero_api
