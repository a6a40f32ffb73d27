// The manikin database: save, list, load, copy, rename, delete; corrupt and newer databases left unchanged.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "manikin/store.hpp"

using namespace fast::manikin;

namespace {
std::filesystem::path fresh(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("fast_test_store_" + name + ".db");
  for (const auto& s : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + s);
  return p;
}
ManikinSpec spec(const std::string& name) {
  ManikinSpec s;
  s.name = name;
  s.body = {1.80, 85, Sex::male, {{"footlength", 0.28}}};
  s.pose = "box";
  s.angles_deg = {{"knee_l.flexion_deg", 60}};
  s.equipment = {find_equipment("container")};
  s.resolution = 16;
  return s;
}
}  // namespace

TEST(Store, SaveListLoadCopyDelete) {
  auto db = open_manikin_database(fresh("crud"));
  EXPECT_EQ(db.schema_version("manikin"), 1);
  save_manikin(db, spec("alpha"));
  EXPECT_THROW(save_manikin(db, spec("alpha")), fast::InputError);  // exists
  copy_manikin(db, "alpha", "beta");
  const auto rows = list_manikins(db);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "alpha");
  EXPECT_EQ(rows[1].name, "beta");
  EXPECT_EQ(rows[1].equipment_items, 1);
  const ManikinSpec b = load_spec(db, "beta");
  EXPECT_EQ(b.body.overrides_m.at("footlength"), 0.28);
  EXPECT_EQ(b.angles_deg.at("knee_l.flexion_deg"), 60);
  EXPECT_EQ(b.equipment.at(0).name, "container");
  // the loaded manikin is the same body as the one built from the spec
  EXPECT_NEAR(load_manikin(db, "beta").total().mass, ManikinModel::build(spec("x")).total().mass, 1e-12);
  delete_manikin(db, "alpha");
  EXPECT_EQ(list_manikins(db).size(), 1u);
  try {
    load_spec(db, "alpha");
    FAIL();
  } catch (const fast::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("beta"), std::string::npos) << e.what();  // lists the known ones
  }
  EXPECT_THROW(delete_manikin(db, "alpha"), fast::InputError);
  EXPECT_THROW(save_manikin(db, spec("bad name!")), fast::InputError);
}

TEST(Store, RenameInOneTransaction) {
  auto db = open_manikin_database(fresh("rename"));
  save_manikin(db, spec("alpha"));
  save_manikin(db, spec("gamma"));
  EXPECT_TRUE(manikin_exists(db, "alpha"));
  rename_manikin(db, "alpha", "beta");
  EXPECT_FALSE(manikin_exists(db, "alpha"));
  const ManikinSpec b = load_spec(db, "beta");
  EXPECT_EQ(b.name, "beta");
  EXPECT_EQ(b.angles_deg, spec("beta").angles_deg);
  EXPECT_EQ(b.equipment.size(), 1u);
  // refused: the new name exists, the old one is absent, the new one is not a name; nothing changes
  EXPECT_THROW(rename_manikin(db, "beta", "gamma"), fast::InputError);
  EXPECT_THROW(rename_manikin(db, "nobody", "delta"), fast::InputError);
  EXPECT_THROW(rename_manikin(db, "beta", "a/b"), fast::InputError);
  const auto rows = list_manikins(db);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].name, "beta");
  EXPECT_EQ(rows[1].name, "gamma");
}

TEST(Store, CorruptDatabaseIsAnErrorAndUnchanged) {
  const auto p = fresh("corrupt");
  const std::string junk(4096, 'x');
  fast::write_file_atomic(p, junk);
  EXPECT_THROW(open_manikin_database(p), fast::InputError);
  EXPECT_EQ(fast::read_file(p), junk);
}

TEST(Store, NewerSchemaIsAnErrorAndUnchanged) {
  const auto p = fresh("newer");
  {
    auto db = open_manikin_database(p);
    save_manikin(db, spec("alpha"));
    // a future FAST migrated the manikin schema to version 2
    const std::string add_colour = "ALTER TABLE manikin ADD COLUMN colour TEXT;";
    auto future = manikin_migrations();
    future.push_back(add_colour);
    db.migrate("manikin", future);
  }
  EXPECT_THROW(open_manikin_database(p), fast::InputError);
  auto db = fast::db::Database::open(p);
  EXPECT_EQ(db.schema_version("manikin"), 2);
  auto st = db.prepare("SELECT count(*) FROM manikin");
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.column_int(0), 1);
}
