#pragma once
// Runs one of the example cases of examples/validation/<name>/case.toml as `fast-flow` does (the
// project root is the tests' working directory), into `out` (emptied first), with `--set`-style
// overrides, no VTK output and no progress line.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "flow/run.hpp"

namespace fast::flow::test {

inline RunResult run_example(const std::string& name, const std::filesystem::path& out,
                             std::vector<std::string> overrides) {
  RunOptions o;
  o.case_file = std::filesystem::path("examples/validation") / name / "case.toml";
  o.output_dir = out;
  o.overrides = std::move(overrides);
  o.overrides.emplace_back("output.vtk=false");
  o.progress = false;
  std::filesystem::remove_all(out);
  return run_flow_case(o);
}

}  // namespace fast::flow::test
