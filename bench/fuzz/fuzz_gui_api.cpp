// Fuzz harness: the JSON API of `fast gui` (gui/api.hpp), the requests as the server hands them on
// after routing. The input is a script of requests, one per line, "<call> <JSON body>":
//   create {...}   body {...}   pose {...}   reach {...}   equip {...}   place <instance> {...}
//   remove <instance>   mass   mesh   undo   redo   save {...}   load {...}   rename {...}   delete <name>
// against one Api on a scratch database, the calls going to the manikin the first `create` made
// (or to the id a line names with "@<id> "). A malformed body is what the server answers 400 for
// (json::parse_error); ApiError and InputError are the API's own refusals. Anything else — above
// all nlohmann's type_error/out_of_range from a body of the wrong shape, which the server would
// answer 500 — is a finding.
#include <nlohmann/json.hpp>
#include <sstream>

#include "fuzz.hpp"
#include "gui/api.hpp"

int fast_fuzz_one(const std::uint8_t* data, std::size_t size) {
  if (size > 2048) return 0;  // the server's body limit is larger, but each line rebuilds a manikin
  const std::string text(fast::fuzz::text_of(data, size));
  const auto db = fast::fuzz::scratch_dir() / "gui.db";
  std::error_code ec;
  std::filesystem::remove(db, ec);
  fast::gui::Api api(db);
  std::string current;
  std::istringstream in(text);
  int lines = 0;
  for (std::string line; std::getline(in, line) && lines < 8; ++lines) {
    std::string id = current;
    if (line.rfind('@', 0) == 0) {
      const auto sp = line.find(' ');
      id = line.substr(1, sp == std::string::npos ? std::string::npos : sp - 1);
      line = sp == std::string::npos ? "" : line.substr(sp + 1);
    }
    const auto sp = line.find(' ');
    const std::string call = line.substr(0, sp);
    std::string rest = sp == std::string::npos ? "" : line.substr(sp + 1);
    auto body = [&] { return nlohmann::json::parse(rest); };
    auto word = [&] {
      const auto w = rest.find(' ');
      std::string first = rest.substr(0, w);
      rest = w == std::string::npos ? "" : rest.substr(w + 1);
      return first;
    };
    try {
      fast::fuzz::reject_input_errors([&] {
        if (call == "create") {
          const auto s = api.create(body());
          if (current.empty() && s.contains("id") && s["id"].is_string()) current = s["id"].get<std::string>();
        } else if (call == "body") {
          api.set_body(id, body());
        } else if (call == "pose") {
          api.set_pose(id, body());
        } else if (call == "reach") {
          api.reach(id, body());
        } else if (call == "equip") {
          api.add_equipment(id, body());
        } else if (call == "place") {
          const std::string instance = word();
          api.place_equipment(id, instance, body());
        } else if (call == "remove") {
          api.remove_equipment(id, rest);
        } else if (call == "mass") {
          api.mass(id);
        } else if (call == "mesh") {
          (void)fast::gui::mesh_binary(api.mesh(id));
        } else if (call == "undo") {
          api.undo(id);
        } else if (call == "redo") {
          api.redo(id);
        } else if (call == "save") {
          api.db_save(body());
        } else if (call == "load") {
          api.db_load(body());
        } else if (call == "rename") {
          api.db_rename(body());
        } else if (call == "delete") {
          api.db_delete(rest);
        }
      });
    } catch (const nlohmann::json::parse_error&) {
      // a body that is not JSON: the server's 400
    } catch (const fast::gui::ApiError&) {
      // the API's own 4xx
    }
  }
  return 0;
}
