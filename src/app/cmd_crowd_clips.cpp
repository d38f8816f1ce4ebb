// troupe crowd clips: the locomotion library of a data folder, and the
// characters of a scene given varied clips from it (crowd/clip_variety.h).
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/commands.h"
#include "app/crowd_clip_options.h"
#include "base/error.h"
#include "crowd/clip_variety.h"
#include "crowd/locomotion.h"
#include "crowd/scene_json.h"
#include "motion/data_folder.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

struct ClipsCliOptions {
  std::string scene, out, data;
  bool keep = false, list = false, json = false;
  ClipCliOptions clips;
};

void run_clips(const ClipsCliOptions& o) {
  const std::string cmd = "crowd clips";
  if (o.scene.empty() && !o.list) throw base::Error(cmd + ": give a scene file, or --list for the library alone");
  if (o.scene.empty() && !o.out.empty()) throw base::Error(cmd + ": --out needs a scene file to write");
  const crowd::LocomotionOptions lo = library_options(o.clips, cmd);
  crowd::ClipChoiceOptions co = choice_options(o.clips, cmd);
  co.replace = !o.keep;
  crowd::Scene scene;
  if (!o.scene.empty()) scene = crowd::load_scene(o.scene);  // a bad scene is refused before the library loads
  const motion::DataFolder data = motion::locate_data_folder(o.data);
  const crowd::LocomotionLibrary library = crowd::load_locomotion_library(data.path, lo);

  ClipOutcome outcome;
  outcome.library = &library;
  if (!o.scene.empty()) {
    outcome.report = crowd::choose_clips(scene, library, co);
    outcome.chosen = true;
    outcome.summary = crowd::summarize_clips(scene, &library);
    if (!o.out.empty()) crowd::save_scene(scene, o.out);
  }
  if (o.json) {
    nlohmann::json j{{"data", data.path}};
    if (!o.scene.empty()) {
      j["scene"] = o.scene;
      j["out"] = o.out;
      j["clips"] = clip_summary_json(outcome);
      nlohmann::json per = nlohmann::json::array();
      for (const auto& c : scene.characters) {
        const crowd::LocomotionClip* l = library.find(c.clip);
        per.push_back({{"id", c.id},
                       {"speed", crowd::character_speed(c, scene.fps)},
                       {"turn_rate_deg_s", crowd::character_turn_rate(c, scene.fps)},
                       {"clip", c.clip},
                       {"clip_phase_s", c.clip_phase_s},
                       {"clip_speed", l ? l->speed : 0.0},
                       {"clip_turn_rate_deg_s", l ? l->turn_rate_deg_s() : 0.0}});
      }
      j["per_character"] = per;
    }
    if (o.list) {
      nlohmann::json clips = nlohmann::json::array();
      for (const auto& c : library.clips)
        clips.push_back({{"path", c.path},
                         {"gait", c.gait},
                         {"content", c.content},
                         {"style", c.style},
                         {"speed", c.speed},
                         {"turn_rate_deg_s", c.turn_rate_deg_s()},
                         {"loop_first", c.loop_first},
                         {"loop_last", c.loop_last},
                         {"loop_s", c.loop_seconds()},
                         {"loop_error_cm", c.loop_error_cm},
                         {"facing_offset_deg", c.facing_offset_deg}});
      j["library"] = clips;
      j["skipped"] = library.skipped;
      j["library_load_s"] = library.load_seconds;
    }
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  if (o.list) {
    fmt::print("{} locomotion clips from {} (loaded in {:.1f} s), by speed:\n", library.clips.size(), data.path,
               library.load_seconds);
    fmt::print("  {:<5} {:<16} {:<15} {:>6} {:>8} {:>6} {:>7} {:>7}  {}\n", "gait", "content", "style", "m/s",
               "turn d/s", "loop s", "ends cm", "facing", "file");
    for (const auto& c : library.clips)
      fmt::print("  {:<5} {:<16} {:<15} {:>6.2f} {:>8.1f} {:>6.2f} {:>7.1f} {:>7.1f}  {}\n", c.gait, c.content, c.style,
                 c.speed, c.turn_rate_deg_s(), c.loop_seconds(), c.loop_error_cm, c.facing_offset_deg, c.path);
    fmt::print("{} skipped:\n", library.skipped.size());
    for (const auto& s : library.skipped) fmt::print("  {}\n", s);
  }
  if (!o.scene.empty()) {
    fmt::print("{}: {} characters\n{}", o.scene, scene.characters.size(), clip_summary_text(outcome));
    if (!o.out.empty()) fmt::print("wrote {}\n", o.out);
  }
}

}  // namespace

void register_crowd_clips(CLI::App& crowd) {
  auto o = std::make_shared<ClipsCliOptions>();
  auto* cmd = crowd.add_subcommand(
      "clips",
      "Give a scene's characters varied locomotion clips matched to their speed and turn rate (neighbours and "
      "group members differ), or list the library.");
  cmd->add_option("scene", o->scene, "Scene file (JSON)");
  cmd->add_option("--out", o->out, "Write the scene with the clips chosen here (default: only report)");
  cmd->add_flag("--keep", o->keep, "Keep the clips characters have; choose only for those without");
  cmd->add_flag("--list", o->list, "List the library's clips (gait, style, speed, turn rate, loop) and the skipped");
  cmd->add_option("--data", o->data, "Data folder with mocap/ (default: $TROUPE_DATA, then ../shared/data)");
  add_clip_options(*cmd, o->clips);
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->footer(
      "Examples:\n"
      "  troupe crowd clips students03.json --out students03-varied.json\n"
      "  troupe crowd clips students03.json --style tired,happy --out tired.json\n"
      "  troupe crowd clips students03.json --style-region=-8,-8,0,10:old --style-ids 12,40:childish --out s.json\n"
      "  troupe crowd clips --list");
  cmd->callback([o] { run_clips(*o); });
}

}  // namespace troupe::app
