#include <fmt/format.h>

#include "aero/configuration.hpp"
#include "core/error.hpp"
#include "manikin/manikin.hpp"
#include "manikin/store.hpp"

// The seam to the manikin module: a saved manikin (or a configuration file) → AeroConfiguration.

namespace fast::aero {

AeroConfiguration load_configuration(const std::string& manikin, const std::filesystem::path& database) {
  const std::filesystem::path as_file(manikin);
  if (as_file.extension() == ".toml") {
    if (!std::filesystem::exists(as_file))
      throw InputError(ErrorContext{.file = manikin, .key = "--manikin", .detail = "no such configuration file"});
    return load_configuration_file(as_file);
  }
  // A saved manikin: built, posed and equipped by the manikin module, in body axes.
  db::Database db = manikin::open_manikin_database(database);
  const manikin::ManikinModel model = manikin::load_manikin(db, manikin);
  return aero_configuration(model, manikin, fmt::format("manikin {} in {}", manikin, database.string()));
}

AeroConfiguration aero_configuration(const manikin::ManikinModel& model, const std::string& name,
                                     const std::string& source) {
  manikin::AeroManikin am = manikin::aero_manikin(model);
  AeroConfiguration c;
  c.name = name;
  c.source = source;
  c.parts.push_back({"manikin", std::move(am.body)});
  for (std::size_t k = 0; k < am.equipment.size(); ++k) {
    std::string name =
        am.equipment[k].tag_names.empty() ? fmt::format("equipment_{}", k + 1) : am.equipment[k].tag_names.front();
    c.parts.push_back({body_name(name), std::move(am.equipment[k])});
  }
  c.mass_kg = am.mass.mass;
  c.inertia_kg_m2 = am.mass.inertia_cg;
  // Body axes with the origin at the cg (the manikin module already puts it there; kept exact).
  if (am.mass.cg.norm() > 0)
    for (auto& p : c.parts)
      for (auto& v : p.mesh.vertices) v -= am.mass.cg;
  c.reference = default_reference(c.parts);
  return c;
}

}  // namespace fast::aero
