// `fast gui`'s HTTP API in-process: a Server on a free loopback port, httplib::Client against it.
// Every number is checked against the manikin library called directly (a second computation).

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/error.hpp"
#include "gui/api.hpp"
#include "gui/server.hpp"
#include "manikin/export.hpp"
#include "manikin/ik.hpp"
#include "manikin/poses.hpp"
#include "manikin/store.hpp"
#include "mesh/mesh_io.hpp"

// after Eigen: httplib pulls in <resolv.h>, whose _res macro breaks Eigen's headers
#include <httplib.h>

namespace {

using nlohmann::json;
using namespace fast::manikin;
namespace fs = std::filesystem;

Eigen::Vector3d v3(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

class GuiServer : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fast_gui_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "www" / "sub");
    std::ofstream(dir_ / "www" / "index.html") << "<!doctype html><title>fast gui</title>";
    std::ofstream(dir_ / "www" / "sub" / "a.js") << "export const a = 1;";
    std::ofstream(dir_ / "secret.txt") << "SECRET-OUTSIDE";
    fast::gui::ServerOptions o;
    o.port = 0;
    o.db_file = dir_ / "gui.db";
    o.static_dir = dir_ / "www";
    o.max_body_bytes = 64 * 1024;
    server_ = std::make_unique<fast::gui::Server>(o);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
    ASSERT_TRUE(server_->wait_until_running(10));
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(120, 0);
    auth_ = {{"X-Fast-Token", server_->token()}};
  }
  void TearDown() override {
    server_->stop();
    if (thread_.joinable()) thread_.join();
    fs::remove_all(dir_);
  }

  // A request with the token; the body parsed as JSON (status in `status`).
  json call(const std::string& method, const std::string& path, const json& body = nullptr, int* status = nullptr) {
    httplib::Result r = method == "GET"      ? client_->Get(path, auth_)
                        : method == "DELETE" ? client_->Delete(path, auth_)
                        : method == "PUT"    ? client_->Put(path, auth_, body.dump(), "application/json")
                                             : client_->Post(path, auth_, body.dump(), "application/json");
    EXPECT_TRUE(r) << method << " " << path;
    if (!r) return nullptr;
    if (status) {
      *status = r->status;
    } else {
      EXPECT_EQ(r->status, 200) << method << " " << path << ": " << r->body;
    }
    return json::parse(r->body, nullptr, false);
  }
  // The error of a request that must fail with `want`: a one-line message.
  std::string refused(const std::string& method, const std::string& path, const json& body, int want) {
    int status = 0;
    const json j = call(method, path, body, &status);
    EXPECT_EQ(status, want) << method << " " << path << ": " << j.dump();
    EXPECT_TRUE(j.contains("error")) << j.dump();
    const std::string e = j.value("error", std::string());
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    return e;
  }
  // The database as the library lists it.
  std::vector<std::string> saved() {
    auto db = open_manikin_database(dir_ / "gui.db");
    std::vector<std::string> n;
    for (const auto& r : list_manikins(db)) n.push_back(r.name + "/" + r.updated_utc);
    return n;
  }

  fs::path dir_;
  std::unique_ptr<fast::gui::Server> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
  httplib::Headers auth_;
};

ManikinSpec body_spec(double stature, double mass, Sex sex) {
  ManikinSpec s;
  s.body = {stature, mass, sex, {}};
  return s;
}

TEST_F(GuiServer, RefusesApiRequestsWithoutTheToken) {
  EXPECT_EQ(client_->Get("/api/info")->status, 401);
  EXPECT_EQ(client_->Get("/api/info", {{"X-Fast-Token", "0123"}})->status, 401);
  EXPECT_EQ(client_->Post("/api/manikins", R"({"stature_m":1.8,"mass_kg":80})", "application/json")->status, 401);
  EXPECT_EQ(client_->Get("/api/db?token=wrong")->status, 401);
  EXPECT_EQ(client_->Get("/api/info", auth_)->status, 200);
  EXPECT_EQ(client_->Get("/api/info?token=" + server_->token())->status, 200);
  EXPECT_TRUE(saved().empty());
  EXPECT_NE(server_->url().find("http://127.0.0.1:" + std::to_string(port_) + "/?token=" + server_->token()),
            std::string::npos);
  EXPECT_EQ(server_->token().size(), 32u);
}

TEST_F(GuiServer, InfoListsPosesJointLimitsAndCatalogue) {
  const json info = call("GET", "/api/info");
  EXPECT_EQ(info.at("poses").get<std::vector<std::string>>(), pose_names());
  EXPECT_EQ(info.at("effectors").get<std::vector<std::string>>(), effector_names());
  ASSERT_EQ(info.at("joints").size(), joint_table().size());
  const auto& j0 = joint_table()[1];
  EXPECT_EQ(info.at("joints")[1].at("name"), j0.name);
  EXPECT_DOUBLE_EQ(info.at("joints")[1].at("dofs")[0].at("max_deg").get<double>(), j0.dofs[0].max_deg);
  ASSERT_EQ(info.at("equipment").size(), builtin_equipment().size());
  EXPECT_DOUBLE_EQ(info.at("equipment")[0].at("mass_kg").get<double>(), builtin_equipment()[0].mass_kg);
}

TEST_F(GuiServer, CreatesAManikinWithTheLibrarysMassProperties) {
  const json s = call("POST", "/api/manikins", {{"stature_m", 1.80}, {"mass_kg", 80}, {"sex", "male"}});
  const ManikinModel m = ManikinModel::build(body_spec(1.80, 80, Sex::male));
  EXPECT_NEAR(s.at("mass").at("mass_kg").get<double>(), m.total().mass, 1e-9);
  EXPECT_LT((v3(s.at("mass").at("cg_m")) - m.total().cg).norm(), 1e-12);
  const Eigen::Matrix3d I = m.total_body().inertia_cg;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.at("mass").at("inertia_kg_m2")[r][c].get<double>(), I(r, c), 1e-12);
  EXPECT_EQ(s.at("mass").at("principal_axes_body").size(), 3u);
  // principal axes in the manikin frame: I·a = λ·a for the inertia in manikin axes
  const Eigen::Matrix3d Rmb = m.to_body().rotation.matrix().transpose();
  const Eigen::Matrix3d Im = Rmb * I * Rmb.transpose();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = v3(s.at("principal_axes_manikin")[static_cast<std::size_t>(k)]);
    const double lambda = s.at("mass").at("principal_moments_kg_m2")[static_cast<std::size_t>(k)].get<double>();
    EXPECT_LT((Im * a - lambda * a).norm(), 1e-9);
  }
  EXPECT_EQ(s.at("skeleton_m").size(), joint_table().size() - 1);  // every joint but the pelvis
  EXPECT_TRUE(s.at("mass").at("warnings").is_array());
  // the same state comes back by id
  const json g = call("GET", "/api/manikins/" + s.at("id").get<std::string>());
  EXPECT_EQ(g.at("mass").at("cg_m"), s.at("mass").at("cg_m"));
  // a percentile preset: the 50th is the survey's mean stature and mass
  const json p = call("POST", "/api/manikins", {{"preset", 50}, {"sex", "female"}});
  for (const auto& pop : ansur2_populations()) {
    if (pop.sex != Sex::female) continue;
    EXPECT_NEAR(p.at("spec").at("stature_m").get<double>(), 1e-3 * pop.stature_mean_mm, 1e-9);
    EXPECT_NEAR(p.at("spec").at("mass_kg").get<double>(), pop.mass_mean_kg, 1e-9);
  }
  EXPECT_NE(p.at("id"), s.at("id"));
}

TEST_F(GuiServer, MeshIsTheLibrarysMeshAndFollowsTheStature) {
  const json s = call("POST", "/api/manikins", {{"stature_m", 1.80}, {"mass_kg", 80}});
  const std::string id = s.at("id");
  const auto lib = ManikinModel::build(body_spec(1.80, 80, Sex::male)).mesh();
  const json mj = call("GET", "/api/manikins/" + id + "/mesh");
  ASSERT_EQ(mj.at("vertices").get<std::size_t>(), lib.vertices.size());
  ASSERT_EQ(mj.at("triangles").get<std::size_t>(), lib.size());
  EXPECT_EQ(mj.at("tag_names").get<std::vector<std::string>>(), lib.tag_names);
  EXPECT_EQ(mj.at("tags").size(), lib.size());
  EXPECT_NEAR(mj.at("positions")[5].get<double>(), lib.vertices[1].z(), 1e-6);
  EXPECT_EQ(mj.at("indices")[4].get<int>(), lib.triangles[1][1]);
  // binary: same arrays
  const auto rb = client_->Get("/api/manikins/" + id + "/mesh?format=bin", auth_);
  ASSERT_EQ(rb->status, 200);
  const std::string& b = rb->body;
  ASSERT_EQ(b.substr(0, 8), "FASTMESH");
  std::uint32_t h = 0;
  std::memcpy(&h, b.data() + 8, 4);
  const json head = json::parse(b.substr(12, h));
  EXPECT_EQ(head.at("triangles").get<std::size_t>(), lib.size());
  const std::size_t off = (12 + h + 3) / 4 * 4;
  ASSERT_EQ(b.size(), off + 4 * (3 * lib.vertices.size() + 3 * lib.size() + lib.size()));
  float z1 = 0;
  std::memcpy(&z1, b.data() + off + 5 * 4, 4);
  EXPECT_NEAR(z1, lib.vertices[1].z(), 1e-6);
  // a shorter stature: the mesh height is the library's for that stature
  const json t = call("PUT", "/api/manikins/" + id + "/body", {{"stature_m", 1.60}});
  const auto lib2 = ManikinModel::build(body_spec(1.60, 80, Sex::male)).mesh().bounds();
  EXPECT_NEAR(t.at("mesh_bounds_m")[1][2].get<double>(), lib2.hi.z(), 1e-12);
  EXPECT_LT(t.at("mesh_bounds_m")[1][2].get<double>(), s.at("mesh_bounds_m")[1][2].get<double>() - 0.1);
  // bad body input: 400, the manikin unchanged
  EXPECT_NE(refused("PUT", "/api/manikins/" + id + "/body", {{"stature_m", 7.0}}, 400), "");
  EXPECT_NE(refused("PUT", "/api/manikins/" + id + "/body", {{"stature_m", "tall"}}, 400).find("stature_m"),
            std::string::npos);
  EXPECT_NE(refused("PUT", "/api/manikins/" + id + "/body", {{"sex", "x"}}, 400), "");
  EXPECT_EQ(call("GET", "/api/manikins/" + id).at("spec").at("stature_m").get<double>(), 1.60);
  EXPECT_NE(refused("GET", "/api/manikins/" + id + "/mesh?format=xml", nullptr, 400), "");
}

TEST_F(GuiServer, PosesAndRefusesAnAngleBeyondItsLimit) {
  const std::string id = call("POST", "/api/manikins", {{"stature_m", 1.75}, {"mass_kg", 75}}).at("id");
  const json box = call("PUT", "/api/manikins/" + id + "/pose", {{"pose", "box"}});
  ManikinSpec spec = body_spec(1.75, 75, Sex::male);
  spec.pose = "box";
  const ManikinModel m = ManikinModel::build(spec);
  EXPECT_EQ(box.at("angles_deg").get<JointAngles>(), m.angles_deg());
  EXPECT_LT((v3(box.at("mass").at("cg_m")) - m.total().cg).norm(), 1e-12);
  const json bent = call("PUT", "/api/manikins/" + id + "/pose", {{"angles_deg", {{"elbow_r.flexion_deg", 90}}}});
  // a joint axis: rotating the child about it by a small angle moves the child's joint as the library's FK does
  for (const auto& b : bent.at("skeleton_m")) {
    if (b.at("joint") != "shoulder_r") continue;
    const JointDef& sh = joint_by_name("shoulder_r");
    ManikinSpec moved = spec;
    moved.angles_deg = bent.at("angles_deg").get<JointAngles>();
    const ManikinModel m0 = ManikinModel::build(moved);
    const std::string key = "shoulder_r." + sh.dofs.back().name;  // the last DOF: rotation after the others
    moved.angles_deg[key] += 1e-4 * 180 / M_PI;
    const ManikinModel m1 = ManikinModel::build(moved);
    const Eigen::Vector3d c = m0.segment_poses()[static_cast<std::size_t>(sh.child)].joint_posed;
    const Eigen::Vector3d p0 = m0.segment_poses()[lower_arm_r].joint_posed;
    const Eigen::Vector3d p1 = m1.segment_poses()[lower_arm_r].joint_posed;
    const Eigen::Vector3d axis = v3(b.at("axes").at(sh.dofs.back().name));
    EXPECT_LT(((p1 - p0) - 1e-4 * axis.cross(p0 - c)).norm(), 1e-7);
  }
  EXPECT_DOUBLE_EQ(bent.at("angles_deg").at("elbow_r.flexion_deg").get<double>(), 90);
  // beyond the limit (0-150 deg): 400 naming the joint and the limit, the pose unchanged
  const std::string e =
      refused("PUT", "/api/manikins/" + id + "/pose", {{"angles_deg", {{"elbow_r.flexion_deg", 170}}}}, 400);
  EXPECT_NE(e.find("elbow_r"), std::string::npos) << e;
  EXPECT_NE(e.find("150"), std::string::npos) << e;
  EXPECT_EQ(e.find("--clamp"), std::string::npos) << e;  // no hint at the command line's option
  EXPECT_NE(refused("PUT", "/api/manikins/" + id + "/pose", {{"angles_deg", {{"elbow_x.flexion_deg", 1}}}}, 400), "");
  EXPECT_NE(refused("PUT", "/api/manikins/" + id + "/pose", {{"pose", "cartwheel"}}, 400).find("box"),
            std::string::npos);
  const json now = call("GET", "/api/manikins/" + id);
  EXPECT_EQ(now.at("angles_deg"), bent.at("angles_deg"));
  EXPECT_EQ(now.at("spec").at("pose"), "box");
}

TEST_F(GuiServer, ReachMovesTheHandToTheTargetTheSolverReaches) {
  const json s = call("POST", "/api/manikins", {{"stature_m", 1.75}, {"mass_kg", 75}});
  const std::string id = s.at("id");
  const ManikinModel m = ManikinModel::build(body_spec(1.75, 75, Sex::male));
  JointAngles lifted = m.angles_deg();
  lifted["shoulder_r.flexion_deg"] = 60;
  lifted["elbow_r.flexion_deg"] = 30;
  const Eigen::Vector3d target = effector_position(m.geometry(), lifted, "hand_r");
  const json r = call("POST", "/api/manikins/" + id + "/reach",
                      {{"effector", "hand_r"}, {"target_m", {target.x(), target.y(), target.z()}}});
  EXPECT_TRUE(r.at("ik").at("converged").get<bool>());
  EXPECT_LT(r.at("ik").at("residual_m").get<double>(), 1e-3);
  // the returned angles put the hand where the library says, at the reported residual
  const Eigen::Vector3d reached = effector_position(m.geometry(), r.at("angles_deg").get<JointAngles>(), "hand_r");
  EXPECT_LT((reached - v3(r.at("ik").at("reached_m"))).norm(), 1e-9);
  EXPECT_NEAR((reached - target).norm(), r.at("ik").at("residual_m").get<double>(), 1e-9);
  EXPECT_LT((v3(r.at("effectors_m").at("hand_r")) - reached).norm(), 1e-12);
  EXPECT_LT((v3(s.at("effectors_m").at("head")) - effector_position(m.geometry(), m.angles_deg(), "head")).norm(),
            1e-12);
  // out of reach: 400 with the distance short, pose unchanged; with clamp the nearest pose
  const std::string far =
      refused("POST", "/api/manikins/" + id + "/reach", {{"effector", "hand_r"}, {"target_m", {3, -3, 1}}}, 400);
  EXPECT_NE(far.find("hand_r"), std::string::npos) << far;
  EXPECT_NE(far.find("out of reach by"), std::string::npos) << far;
  EXPECT_EQ(far.find("--clamp"), std::string::npos) << far;
  EXPECT_EQ(call("GET", "/api/manikins/" + id).at("angles_deg"), r.at("angles_deg"));
  const json c = call("POST", "/api/manikins/" + id + "/reach",
                      {{"effector", "hand_r"}, {"target_m", {3, -3, 1}}, {"clamp", true}});
  EXPECT_FALSE(c.at("ik").at("converged").get<bool>());
  EXPECT_GT(c.at("ik").at("residual_m").get<double>(), 1.0);
  EXPECT_NE(refused("POST", "/api/manikins/" + id + "/reach", {{"effector", "tail"}, {"target_m", {0, 0, 1}}}, 400),
            "");
  EXPECT_NE(refused("POST", "/api/manikins/" + id + "/reach", {{"effector", "head"}, {"target_m", {0, 1}}}, 400), "");
}

TEST_F(GuiServer, EquipmentMovesTheCgByWhatTheLibraryComputes) {
  const json s = call("POST", "/api/manikins", {{"stature_m", 1.80}, {"mass_kg", 80}});
  const std::string id = s.at("id");
  const json e = call("POST", "/api/manikins/" + id + "/equipment", {{"item", "container"}});
  ManikinSpec spec = body_spec(1.80, 80, Sex::male);
  spec.equipment = {find_equipment("container")};
  const ManikinModel m = ManikinModel::build(spec);
  EXPECT_NEAR(e.at("mass").at("mass_kg").get<double>() - s.at("mass").at("mass_kg").get<double>(),
              find_equipment("container").mass_kg, 1e-9);
  EXPECT_LT((v3(e.at("mass").at("cg_m")) - m.total().cg).norm(), 1e-12);
  EXPECT_EQ(e.at("equipment"), json::array({"container"}));
  EXPECT_NE(refused("POST", "/api/manikins/" + id + "/equipment", {{"item", "piano"}}, 400).find("container"),
            std::string::npos);
  EXPECT_NE(refused("DELETE", "/api/manikins/" + id + "/equipment/helmet", nullptr, 404), "");
  // moved 5 cm back and turned 10 deg about z: the cg the library computes for that placement
  const json moved = call("PUT", "/api/manikins/" + id + "/equipment/container",
                          {{"offset_m", {-0.05, 0, 0}}, {"rotation_deg", {0, 0, 10}}});
  spec.equipment[0].offset_m = Eigen::Vector3d(-0.05, 0, 0);
  spec.equipment[0].rotation_deg = Eigen::Vector3d(0, 0, 10);
  const ManikinModel placed = ManikinModel::build(spec);
  EXPECT_LT((v3(moved.at("mass").at("cg_m")) - placed.total().cg).norm(), 1e-12);
  EXPECT_GT((placed.total().cg - m.total().cg).norm(), 1e-4);
  EXPECT_DOUBLE_EQ(moved.at("spec").at("equipment")[0].at("offset_m")[0].get<double>(), -0.05);
  refused("PUT", "/api/manikins/" + id + "/equipment/container", {{"offset_m", {5, 0, 0}}}, 400);
  refused("PUT", "/api/manikins/" + id + "/equipment/container", {{"rotation_deg", {0, "x", 0}}}, 400);
  refused("PUT", "/api/manikins/" + id + "/equipment/container", json::object(), 400);
  refused("PUT", "/api/manikins/" + id + "/equipment/helmet", {{"offset_m", {0, 0, 0}}}, 404);
  EXPECT_EQ(call("GET", "/api/manikins/" + id).at("mass").at("cg_m"), moved.at("mass").at("cg_m"));
  const json r = call("DELETE", "/api/manikins/" + id + "/equipment/container");  // the moved one
  EXPECT_EQ(r.at("mass").at("cg_m"), s.at("mass").at("cg_m"));
  EXPECT_TRUE(r.at("equipment").empty());
}

TEST_F(GuiServer, UploadsAUserMeshAsAnItemAndRefusesMalformedOnes) {
  const json s = call("POST", "/api/manikins", {{"stature_m", 1.80}, {"mass_kg", 80}});
  const std::string id = s.at("id");
  // a closed ellipsoid written by the library, 3 kg on the upper torso's back
  const fs::path stl = dir_ / "pod.stl";
  fast::mesh::write_stl(stl, superellipsoid_mesh(Eigen::Vector3d(0.1, 0.15, 0.2), 2, 24, "pod"));
  std::ifstream in(stl, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string q = "/api/manikins/" + id + "/equipment/upload?name=pod&mass_kg=3&segment=upper_torso&anchor=back";
  const auto r = client_->Post(q, auth_, bytes, "application/octet-stream");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json u = json::parse(r->body);
  EXPECT_EQ(u.at("equipment"), json::array({"pod"}));
  EquipmentDef e;
  e.name = "pod";
  e.shape = "mesh";
  e.file = stl.string();
  e.mass_kg = 3;
  e.segment = "upper_torso";
  e.anchor = "back";
  ManikinSpec spec = body_spec(1.80, 80, Sex::male);
  spec.equipment = {e};
  const ManikinModel m = ManikinModel::build(spec);
  EXPECT_NEAR(u.at("mass").at("mass_kg").get<double>(), 83, 1e-9);
  EXPECT_LT((v3(u.at("mass").at("cg_m")) - m.total().cg).norm(), 1e-9);
  const fs::path kept = u.at("spec").at("equipment")[0].at("file").get<std::string>();
  EXPECT_TRUE(fs::is_regular_file(kept)) << kept;
  EXPECT_EQ(kept.parent_path(), fs::absolute(dir_ / "gui.db.meshes"));

  // refused: garbage, an open surface, missing or bad parameters; nothing kept, nothing changed
  const auto count = [&] {
    return std::distance(fs::directory_iterator(kept.parent_path()), fs::directory_iterator{});
  };
  const auto files = count();
  const auto garbage = client_->Post(q, auth_, "solid x\nfacet nonsense\n", "application/octet-stream");
  EXPECT_EQ(garbage->status, 400) << garbage->body;
  fast::mesh::TriangleMesh<fast::frame::Manikin> open;
  open.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  open.triangles = {{0, 1, 2}};
  open.tags = {0};
  open.tag_names = {"open"};
  fast::mesh::write_stl(dir_ / "open.stl", open);
  std::ifstream oin(dir_ / "open.stl", std::ios::binary);
  const std::string obytes((std::istreambuf_iterator<char>(oin)), std::istreambuf_iterator<char>());
  const auto o = client_->Post(q, auth_, obytes, "application/octet-stream");
  EXPECT_EQ(o->status, 400) << o->body;
  EXPECT_NE(o->body.find("closed"), std::string::npos) << o->body;
  for (const std::string bad :
       {"?name=pod&segment=upper_torso", "?name=pod&mass_kg=-1&segment=upper_torso", "?name=pod&mass_kg=3&segment=tail",
        "?name=../x&mass_kg=3&segment=head", "?name=pod&mass_kg=3&segment=head&anchor=inside",
        "?name=pod&mass_kg=3&segment=head&format=dwg"}) {
    const auto b =
        client_->Post("/api/manikins/" + id + "/equipment/upload" + bad, auth_, bytes, "application/octet-stream");
    EXPECT_EQ(b->status, 400) << bad << ": " << b->body;
  }
  EXPECT_EQ(count(), files);
  EXPECT_EQ(call("GET", "/api/manikins/" + id).at("equipment"), json::array({"pod"}));
  EXPECT_TRUE(saved().empty());
}

TEST_F(GuiServer, UndoAndRedoEdits) {
  const json s0 = call("POST", "/api/manikins", {{"stature_m", 1.80}, {"mass_kg", 80}});
  const std::string id = s0.at("id");
  EXPECT_EQ(s0.at("undo"), 0);
  refused("POST", "/api/manikins/" + id + "/undo", nullptr, 409);
  const json s1 = call("PUT", "/api/manikins/" + id + "/pose", {{"pose", "box"}});
  const json s2 = call("POST", "/api/manikins/" + id + "/equipment", {{"item", "container"}});
  refused("PUT", "/api/manikins/" + id + "/pose", {{"angles_deg", {{"knee_l.flexion_deg", -90}}}}, 400);  // no step
  EXPECT_EQ(call("GET", "/api/manikins/" + id).at("undo"), 2);
  const json u1 = call("POST", "/api/manikins/" + id + "/undo");
  EXPECT_EQ(u1.at("mass").at("cg_m"), s1.at("mass").at("cg_m"));
  EXPECT_TRUE(u1.at("equipment").empty());
  const json u0 = call("POST", "/api/manikins/" + id + "/undo");
  EXPECT_EQ(u0.at("spec"), s0.at("spec"));
  EXPECT_EQ(u0.at("redo"), 2);
  const json r1 = call("POST", "/api/manikins/" + id + "/redo");
  EXPECT_EQ(r1.at("spec"), s1.at("spec"));
  EXPECT_EQ(call("POST", "/api/manikins/" + id + "/redo").at("spec"), s2.at("spec"));
  refused("POST", "/api/manikins/" + id + "/redo", nullptr, 409);
  // a new edit after an undo drops the redo steps
  call("POST", "/api/manikins/" + id + "/undo");
  EXPECT_EQ(call("PUT", "/api/manikins/" + id + "/body", {{"mass_kg", 90}}).at("redo"), 0);
}

TEST_F(GuiServer, UnknownManikinsAndRoutesAre404) {
  EXPECT_NE(refused("GET", "/api/manikins/m99", nullptr, 404).find("m99"), std::string::npos);
  refused("PUT", "/api/manikins/m99/pose", {{"pose", "box"}}, 404);
  refused("GET", "/api/manikins/m99/mesh", nullptr, 404);
  refused("POST", "/api/manikins/m99/equipment", {{"item", "container"}}, 404);
  refused("POST", "/api/db/load", {{"name", "nobody"}}, 404);
  refused("DELETE", "/api/db/nobody", nullptr, 404);
  refused("GET", "/api/nothing", nullptr, 404);
  EXPECT_TRUE(saved().empty());
}

TEST_F(GuiServer, DatabaseSaveLoadRenameDeleteAndUnchangedAfterBadRequests) {
  const json s = call("POST", "/api/manikins", {{"stature_m", 1.70}, {"mass_kg", 70}, {"sex", "female"}});
  const std::string id = s.at("id");
  call("POST", "/api/manikins/" + id + "/equipment", {{"item", "helmet"}});
  call("POST", "/api/db/save", {{"id", id}, {"name", "alice"}});
  auto db = open_manikin_database(dir_ / "gui.db");
  const ManikinModel stored = load_manikin(db, "alice");
  EXPECT_EQ(stored.spec().equipment.size(), 1u);
  EXPECT_DOUBLE_EQ(stored.spec().body.stature_m, 1.70);
  const json list = call("GET", "/api/db");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].at("name"), "alice");
  EXPECT_EQ(list[0].at("equipment_items"), 1);

  const auto before = saved();
  refused("POST", "/api/db/save", {{"id", id}, {"name", "alice"}}, 409);
  refused("POST", "/api/db/save", {{"id", id}, {"name", "../evil"}}, 400);
  refused("POST", "/api/db/save", {{"id", "m42"}, {"name", "bob"}}, 404);
  refused("POST", "/api/db/save", {{"name", "bob"}}, 400);
  refused("POST", "/api/db/rename", {{"from", "alice"}, {"to", "bad name"}}, 400);
  refused("POST", "/api/db/rename", {{"from", "nobody"}, {"to", "bob"}}, 404);
  refused("POST", "/api/manikins", {{"stature_m", 1.7}}, 400);
  refused("POST", "/api/manikins", {{"stature_m", 1.7}, {"mass_kg", 2}}, 400);
  EXPECT_EQ(saved(), before);

  const json loaded = call("POST", "/api/db/load", {{"name", "alice"}});
  EXPECT_NE(loaded.at("id"), s.at("id"));
  EXPECT_EQ(loaded.at("name"), "alice");
  EXPECT_LT((v3(loaded.at("mass").at("cg_m")) - stored.total().cg).norm(), 1e-12);
  call("POST", "/api/db/rename", {{"from", "alice"}, {"to", "bob"}});
  EXPECT_FALSE(manikin_exists(db, "alice"));
  EXPECT_TRUE(manikin_exists(db, "bob"));
  call("POST", "/api/db/save", {{"id", loaded.at("id")}, {"name", "bob"}, {"replace", true}});
  EXPECT_TRUE(call("DELETE", "/api/db/bob").empty());
  EXPECT_TRUE(list_manikins(db).empty());
}

TEST_F(GuiServer, MalformedAndOversizeRequests) {
  const auto r = client_->Post("/api/manikins", auth_, "{not json", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("not JSON"), std::string::npos) << r->body;
  refused("POST", "/api/manikins", json::array({1, 2}), 400);
  const std::string big(100 * 1024, ' ');
  const auto o = client_->Post("/api/manikins", auth_, big, "application/json");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->status, 413);
  EXPECT_TRUE(saved().empty());
}

TEST_F(GuiServer, StaticFilesStayInsideTheFolder) {
  const auto index = client_->Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->body.find("fast gui"), std::string::npos);
  const auto js = client_->Get("/sub/a.js");
  EXPECT_EQ(js->status, 200);
  EXPECT_NE(js->get_header_value("Content-Type").find("text/javascript"), std::string::npos);
  for (const std::string p :
       {"/../secret.txt", "/sub/../../secret.txt", "/%2e%2e/secret.txt", "/sub/%2E%2E/%2E%2E/secret.txt",
        "/..%2fsecret.txt", "/sub\\..\\..\\secret.txt", "/missing.html", "/sub"}) {
    const auto r = client_->Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_EQ(r->status, 404) << p;
    EXPECT_EQ(r->body.find("SECRET"), std::string::npos) << p;
  }
  // a link out of the folder is not followed
  fs::create_symlink(dir_ / "secret.txt", dir_ / "www" / "link.txt");
  EXPECT_EQ(client_->Get("/link.txt")->status, 404);
  EXPECT_EQ(client_->Post("/index.html", "", "text/plain")->status, 404);
}

TEST_F(GuiServer, ExportsTheLibrarysFile) {
  const std::string id = call("POST", "/api/manikins", {{"stature_m", 1.80}, {"mass_kg", 80}}).at("id");
  call("POST", "/api/db/save", {{"id", id}, {"name", "exp"}});
  const auto r = client_->Get("/api/manikins/" + id + "/export?format=stl&surface=shells", auth_);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_NE(r->get_header_value("Content-Disposition").find("exp.stl"), std::string::npos);
  const ManikinModel m = ManikinModel::build(body_spec(1.80, 80, Sex::male));
  const fs::path f = dir_ / "direct.stl";
  export_geometry(m, ExportFormat::stl, ExportFrame::manikin, f, ExportSurface::shells);
  EXPECT_EQ(r->body.size(), fs::file_size(f));
  const auto g = client_->Get("/api/manikins/" + id + "/export?format=glb&surface=shells&token=" + server_->token());
  ASSERT_EQ(g->status, 200);
  EXPECT_EQ(g->body.substr(0, 4), "glTF");
  refused("GET", "/api/manikins/" + id + "/export?format=dwg", nullptr, 400);
  refused("GET", "/api/manikins/" + id + "/export?format=stl&surface=half", nullptr, 400);
}

TEST(GuiApi, NormalQuantileAndPresets) {
  EXPECT_NEAR(fast::gui::normal_quantile(0.5), 0, 1e-10);
  EXPECT_NEAR(fast::gui::normal_quantile(0.975), 1.959963985, 1e-8);
  EXPECT_NEAR(fast::gui::normal_quantile(0.05), -1.644853627, 1e-8);
  const auto p95 = fast::gui::percentile_preset(Sex::male, 95);
  const auto p5 = fast::gui::percentile_preset(Sex::male, 5);
  for (const auto& pop : ansur2_populations()) {
    if (pop.sex != Sex::male) continue;
    EXPECT_NEAR(p95.stature_m + p5.stature_m, 2e-3 * pop.stature_mean_mm, 1e-9);
    EXPECT_NEAR(p95.mass_kg - p5.mass_kg, 2 * 1.644853627 * pop.mass_sd_kg, 1e-6);
  }
  EXPECT_THROW(fast::gui::percentile_preset(Sex::male, 0), fast::gui::ApiError);
  EXPECT_TRUE(fast::gui::is_loopback_host("127.0.0.1"));
  EXPECT_FALSE(fast::gui::is_loopback_host("0.0.0.0"));
}

}  // namespace

namespace {

// Brotli (httplib's quality 11: seconds per megabyte) is never chosen, whatever the client accepts;
// gzip still is.
TEST_F(GuiServer, AnswersWithGzipNotBrotli) {
  for (const char* accept : {"gzip, deflate, br, zstd", "br", "br;q=1.0, gzip;q=0.5"}) {
    httplib::Headers h = auth_;
    h.emplace("Accept-Encoding", accept);
    const auto r = client_->Get("/api/info", h);
    ASSERT_TRUE(r) << accept;
    EXPECT_EQ(r->status, 200);
    EXPECT_NE(r->get_header_value("Content-Encoding"), "br") << accept;
    EXPECT_EQ(r->get_header_value("Content-Encoding"), std::string(accept) == "br" ? "" : "gzip") << accept;
    EXPECT_TRUE(json::parse(r->body, nullptr, false).contains("poses"));
  }
}

}  // namespace
