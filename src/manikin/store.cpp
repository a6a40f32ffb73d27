#include "manikin/store.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>

#include "core/error.hpp"
#include "manikin/spec_json.hpp"

namespace fast::manikin {

const std::vector<std::string>& manikin_migrations() {
  static const std::vector<std::string> m = {
      "CREATE TABLE manikin ("
      " name TEXT PRIMARY KEY,"
      " spec_json TEXT NOT NULL,"
      " stature_m REAL NOT NULL, mass_kg REAL NOT NULL, sex TEXT NOT NULL, pose TEXT NOT NULL,"
      " created_utc TEXT NOT NULL, updated_utc TEXT NOT NULL);"};
  return m;
}

db::Database open_manikin_database(const std::filesystem::path& file) {
  auto db = db::Database::open(file);
  db.migrate("manikin", manikin_migrations());
  return db;
}

void check_manikin_name(const std::string& name) {
  const bool ok = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  });
  if (!ok)
    throw InputError(
        ErrorContext{.key = "name", .value = name, .expected = "1-64 characters of letters, digits, '-', '_' or '.'"});
}

namespace {

std::vector<std::string> names(db::Database& db) {
  std::vector<std::string> n;
  auto st = db.prepare("SELECT name FROM manikin ORDER BY name");
  while (st.step()) n.push_back(st.column_text(0));
  return n;
}

[[noreturn]] void not_found(db::Database& db, const std::string& name) {
  const auto known = names(db);
  throw InputError(ErrorContext{.file = db.path(),
                                .key = "manikin",
                                .value = name,
                                .expected = known.empty() ? std::string("a saved manikin (the database has none)")
                                                          : fmt::format("one of: {}", fmt::join(known, ", "))});
}

bool exists(db::Database& db, const std::string& name) {
  auto st = db.prepare("SELECT 1 FROM manikin WHERE name = ?1");
  st.bind(1, name);
  return st.step();
}

}  // namespace

bool manikin_exists(db::Database& db, const std::string& name) {
  return exists(db, name);
}

void save_manikin(db::Database& db, const ManikinSpec& spec, bool replace) {
  check_manikin_name(spec.name);
  const std::string json = spec_to_json(spec).dump();
  db.transaction([&] {
    if (exists(db, spec.name)) {
      if (!replace)
        throw InputError(ErrorContext{.file = db.path(),
                                      .key = "manikin",
                                      .value = spec.name,
                                      .expected = "a new name (it exists; delete it first or choose another)"});
      auto st = db.prepare(
          "UPDATE manikin SET spec_json = ?2, stature_m = ?3, mass_kg = ?4, sex = ?5, pose = ?6,"
          " updated_utc = strftime('%Y-%m-%dT%H:%M:%SZ','now') WHERE name = ?1");
      st.bind(1, spec.name)
          .bind(2, json)
          .bind(3, spec.body.stature_m)
          .bind(4, spec.body.mass_kg)
          .bind(5, to_string(spec.body.sex))
          .bind(6, spec.pose);
      st.run();
    } else {
      auto st = db.prepare(
          "INSERT INTO manikin(name, spec_json, stature_m, mass_kg, sex, pose, created_utc, updated_utc)"
          " VALUES (?1, ?2, ?3, ?4, ?5, ?6, strftime('%Y-%m-%dT%H:%M:%SZ','now'), "
          "strftime('%Y-%m-%dT%H:%M:%SZ','now'))");
      st.bind(1, spec.name)
          .bind(2, json)
          .bind(3, spec.body.stature_m)
          .bind(4, spec.body.mass_kg)
          .bind(5, to_string(spec.body.sex))
          .bind(6, spec.pose);
      st.run();
    }
  });
}

ManikinSpec load_spec(db::Database& db, const std::string& name) {
  auto st = db.prepare("SELECT spec_json FROM manikin WHERE name = ?1");
  st.bind(1, name);
  if (!st.step()) not_found(db, name);
  const std::string text = st.column_text(0);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(ErrorContext{.file = db.path(),
                                  .key = "manikin",
                                  .value = name,
                                  .expected = "a readable stored specification",
                                  .detail = e.what()});
  }
  ManikinSpec s = spec_from_json(j, db.path() + ": manikin " + name);
  s.name = name;
  return s;
}

ManikinModel load_manikin(db::Database& db, const std::string& name) {
  return ManikinModel::build(load_spec(db, name));
}

std::vector<ManikinRow> list_manikins(db::Database& db) {
  std::vector<ManikinRow> rows;
  auto st = db.prepare("SELECT name, stature_m, mass_kg, sex, pose, updated_utc, spec_json FROM manikin ORDER BY name");
  while (st.step()) {
    ManikinRow r{st.column_text(0),
                 st.column_double(1),
                 st.column_double(2),
                 st.column_text(3),
                 st.column_text(4),
                 st.column_text(5),
                 0};
    try {
      r.equipment_items = static_cast<int>(nlohmann::json::parse(st.column_text(6)).at("equipment").size());
    } catch (const nlohmann::json::exception&) {
      r.equipment_items = -1;
    }
    rows.push_back(r);
  }
  return rows;
}

void copy_manikin(db::Database& db, const std::string& from, const std::string& to) {
  check_manikin_name(to);
  db.transaction([&] {
    ManikinSpec s = load_spec(db, from);
    s.name = to;
    save_manikin(db, s, false);
  });
}

void rename_manikin(db::Database& db, const std::string& from, const std::string& to) {
  check_manikin_name(to);
  db.transaction([&] {
    copy_manikin(db, from, to);
    delete_manikin(db, from);
  });
}

void delete_manikin(db::Database& db, const std::string& name) {
  db.transaction([&] {
    auto st = db.prepare("DELETE FROM manikin WHERE name = ?1");
    st.bind(1, name);
    st.run();
    if (db.changes() == 0) not_found(db, name);
  });
}

}  // namespace fast::manikin
