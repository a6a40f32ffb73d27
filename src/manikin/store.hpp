#pragma once
// Named manikins in the workspace database (core/database.hpp: WAL, busy timeout, transactions,
// versioned migrations). Module "manikin", schema version 1:
//
//   CREATE TABLE manikin (
//     name        TEXT PRIMARY KEY,          -- the user's name for the manikin
//     spec_json   TEXT NOT NULL,             -- spec_to_json(): inputs, overrides, pose, equipment
//     stature_m   REAL NOT NULL, mass_kg REAL NOT NULL, sex TEXT NOT NULL, pose TEXT NOT NULL,
//     created_utc TEXT NOT NULL, updated_utc TEXT NOT NULL);
//
// Every write runs in one transaction; a failure leaves the database as it was. A file that is not
// an SQLite database, a corrupt one, or a schema newer than this FAST knows: InputError, unchanged.

#include <filesystem>
#include <string>
#include <vector>

#include "core/database.hpp"
#include "manikin/manikin.hpp"

namespace fast::manikin {

// Open the workspace database and bring the manikin schema up to date.
db::Database open_manikin_database(const std::filesystem::path& file);
const std::vector<std::string>& manikin_migrations();

struct ManikinRow {
  std::string name;
  double stature_m = 0, mass_kg = 0;
  std::string sex, pose, updated_utc;
  int equipment_items = 0;
};

// Names must be 1–64 characters of letters, digits, '-', '_', '.'.
void check_manikin_name(const std::string& name);
// Save (insert, or replace when `replace`); InputError when the name exists and !replace.
void save_manikin(db::Database& db, const ManikinSpec& spec, bool replace = false);
// InputError "no manikin named X (known: ...)" when absent.
ManikinSpec load_spec(db::Database& db, const std::string& name);
// The built, posed, equipped manikin of a saved name: the one call for downstream modules.
ManikinModel load_manikin(db::Database& db, const std::string& name);
std::vector<ManikinRow> list_manikins(db::Database& db);
void copy_manikin(db::Database& db, const std::string& from, const std::string& to);
// Rename in one transaction (copy, then delete the old row); InputError when `from` is absent or `to` exists.
void rename_manikin(db::Database& db, const std::string& from, const std::string& to);
bool manikin_exists(db::Database& db, const std::string& name);
void delete_manikin(db::Database& db, const std::string& name);

}  // namespace fast::manikin
