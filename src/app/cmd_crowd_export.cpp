// troupe crowd export: a scene's characters as full-body motion (BVH per
// character, one glTF of the whole crowd) and its paths as CSV.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <charconv>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/crowd_clip_options.h"
#include "app/perf_cli.h"
#include "base/error.h"
#include "base/text.h"
#include "crowd/export_gltf.h"
#include "crowd/export_scene.h"
#include "crowd/locomotion.h"
#include "crowd/scene_json.h"
#include "motion/data_folder.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

struct ExportCliOptions {
  std::string scene, bvh_dir, gltf, csv, data, characters, play_rate = "speed";
  bool no_cleanup = false;
  bool json = false;
  bool reassign = false;
  ClipCliOptions clips;
};

// "3,17,40" → indices of the characters with those ids, in that order; all when empty.
std::vector<int> select_characters(const crowd::Scene& scene, const std::string& list) {
  std::vector<int> out;
  if (list.empty()) {
    for (int c = 0; c < static_cast<int>(scene.characters.size()); ++c) out.push_back(c);
    return out;
  }
  std::map<long, int> by_id;
  for (int c = 0; c < static_cast<int>(scene.characters.size()); ++c) by_id[scene.characters[c].id] = c;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view item = std::string_view(list).substr(start, comma - start);
    long id = 0;
    const auto r = std::from_chars(item.data(), item.data() + item.size(), id);
    if (item.empty() || r.ec != std::errc() || r.ptr != item.data() + item.size())
      throw base::Error("crowd export: --characters: expected comma-separated character ids (e.g. 3,17,40), got " +
                        base::quote_token(std::string(item)));
    const auto it = by_id.find(id);
    if (it == by_id.end())
      throw base::Error("crowd export: --characters: the scene has no character with id " + std::to_string(id));
    out.push_back(it->second);
    start = comma + 1;
  }
  return out;
}

using CharacterResult = crowd::ExportedCharacter;

double pooled(const std::vector<CharacterResult>& rs, bool after) {
  double sum = 0;
  long steps = 0;
  for (const auto& r : rs) {
    const auto& s = after ? r.report.feet.after : r.report.feet.before;
    sum += s.mean_speed_cm_s * static_cast<double>(s.steps);
    steps += s.steps;
  }
  return steps > 0 ? sum / static_cast<double>(steps) : 0.0;
}

void run_export(const ExportCliOptions& o) {
  if (o.bvh_dir.empty() && o.gltf.empty() && o.csv.empty())
    throw base::Error("crowd export: nothing to export; give --bvh DIR, --gltf FILE (.gltf or .glb) or --csv FILE");
  if (!o.gltf.empty()) crowd::gltf_container_for(o.gltf);  // a bad name is refused before anything is written
  crowd::ExportRequest rq;
  rq.library = library_options(o.clips, "crowd export");
  rq.choice = choice_options(o.clips, "crowd export");
  rq.reassign = o.reassign;
  const crowd::Scene scene = crowd::load_scene(o.scene);
  rq.characters = select_characters(scene, o.characters);
  if (styles_given(o.clips) && !o.reassign) {
    bool without = false;
    for (const int c : rq.characters) without = without || scene.characters[static_cast<std::size_t>(c)].clip.empty();
    if (!without)
      throw base::Error(
          "crowd export: the styles apply to the characters whose clip is chosen here, and every exported character "
          "has a clip in the scene; add --reassign to choose theirs again for this export");
  }
  if (o.play_rate == "speed")
    rq.full_body.play_rate = crowd::PlayRate::speed;
  else if (o.play_rate == "time-track")
    rq.full_body.play_rate = crowd::PlayRate::time_track;
  else
    throw base::Error("crowd export: --play-rate: expected speed or time-track, got " + base::quote_token(o.play_rate));
  rq.full_body.clean_feet = !o.no_cleanup;
  const crowd::FullBodyOptions& fbo = rq.full_body;
  rq.bvh_dir = o.bvh_dir, rq.gltf = o.gltf, rq.csv = o.csv;
  std::string data_dir;
  if (!o.bvh_dir.empty() || !o.gltf.empty()) data_dir = rq.data_dir = motion::locate_data_folder(o.data).path;
  rq.progress = [](int done, int total, long id) {
    progress_line(fmt::format("crowd export: character {}/{} (id {})", done + 1, total, id));
  };
  const crowd::ExportResult ex = crowd::export_scene(scene, rq);
  progress_line("", true);
  const std::vector<int>& selected = rq.characters;
  const std::vector<std::string>& files = ex.files;
  const std::vector<CharacterResult>& results = ex.characters;
  const long frames = ex.frames, rows = ex.csv_rows;

  int matched = 0, contacts = 0, gait_changes = 0;
  for (const auto& r : results) {
    matched += r.matched_here ? 1 : 0;
    gait_changes += r.gait_clip.empty() ? 0 : 1;
    contacts += r.report.feet.contacts;
  }
  ClipOutcome outcome;
  outcome.summary = ex.clips;
  outcome.chosen = ex.chosen;
  outcome.report = ex.choice;
  const double before = pooled(results, false), after = pooled(results, true);
  if (o.json) {
    nlohmann::json per = nlohmann::json::array();
    for (const auto& r : results)
      per.push_back({{"id", r.id},
                     {"clip", r.clip},
                     {"clip_phase_s", r.clip_phase_s},
                     {"matched_at_export", r.matched_here},
                     {"gait_clip", r.gait_clip},
                     {"frames", r.report.frames},
                     {"mean_play_rate", r.report.mean_play_rate},
                     {"contacts", r.report.feet.contacts},
                     {"foot_sliding_before_cm_s", r.report.feet.before.mean_speed_cm_s},
                     {"foot_sliding_after_cm_s", r.report.feet.after.mean_speed_cm_s},
                     {"max_pin_error_cm", r.report.feet.max_pin_error_cm}});
    nlohmann::json j{{"scene", o.scene},
                     {"characters", selected.size()},
                     {"frames", frames},
                     {"fps", scene.fps},
                     {"csv_rows", rows},
                     {"files", files},
                     {"data", data_dir},
                     {"contacts", contacts},
                     {"gait_changes", gait_changes},
                     {"foot_sliding_before_cm_s", before},
                     {"foot_sliding_after_cm_s", after},
                     {"clips", clip_summary_json(outcome)},
                     {"per_character", per}};
    if (ex.library_clips > 0) {
      j["clips"]["library_clips"] = ex.library_clips;
      j["clips"]["library_skipped"] = ex.library_skipped;
      j["clips"]["library_load_s"] = ex.library_load_s;
    }
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  if (!results.empty()) {
    fmt::print("{}: {} characters, {} frames at {:g} fps{}\n", o.scene, results.size(), frames, scene.fps,
               matched ? fmt::format(" ({} given a clip here)", matched) : "");
    fmt::print("{}", clip_summary_text(outcome));
    if (ex.library_clips > 0)
      fmt::print("  library: {} clips ({} skipped), loaded in {:.1f} s\n", ex.library_clips, ex.library_skipped,
                 ex.library_load_s);
    if (gait_changes > 0)
      fmt::print("  {} characters change gait in the scene's regions (blended to a clip of the region's gait)\n",
                 gait_changes);
    fmt::print("foot sliding during {} contacts: {:.1f} cm/s before cleanup, {:.1f} cm/s after{}\n", contacts, before,
               after, fbo.clean_feet ? "" : " (cleanup off)");
  }
  if (!o.bvh_dir.empty()) fmt::print("wrote {} BVH files to {}\n", results.size(), o.bvh_dir);
  if (!o.gltf.empty()) fmt::print("wrote {} ({} characters)\n", o.gltf, results.size());
  if (!o.csv.empty()) fmt::print("wrote {} ({} rows)\n", o.csv, rows);
}

}  // namespace

void register_crowd_export(CLI::App& crowd) {
  auto o = std::make_shared<ExportCliOptions>();
  auto* cmd =
      crowd.add_subcommand("export", "Export a scene: full-body BVH per character, the crowd as glTF, paths as CSV.");
  cmd->add_option("scene", o->scene, "Scene file (JSON)")->required();
  cmd->add_option("--bvh", o->bvh_dir, "Folder for one BVH per character (<id>.bvh)");
  cmd->add_option("--gltf", o->gltf, "glTF 2.0 file of all characters (.gltf with embedded buffer, or .glb)");
  cmd->add_option("--csv", o->csv, "CSV of the paths: id,frame,time,x,y");
  cmd->add_option("--data", o->data, "Data folder with mocap/ (default: $TROUPE_DATA, then ../shared/data)");
  cmd->add_option("--characters", o->characters, "Only these character ids, comma-separated (default: all)");
  cmd->add_option("--play-rate", o->play_rate,
                  "speed: the clip's play rate follows the path's speed so feet do not slide; time-track: the clip "
                  "plays at the time track's pace")
      ->capture_default_str();
  cmd->add_flag("--no-cleanup", o->no_cleanup, "Keep the foot sliding (no contact IK)");
  cmd->add_flag("--reassign", o->reassign,
                "Choose every exported character's clip again for this export (default: only those without one; "
                "the scene file is not changed)");
  add_clip_options(*cmd, o->clips);
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->footer(
      "Examples:\n"
      "  troupe crowd export zara01.json --bvh zara01-bvh --gltf zara01.glb --csv zara01.csv\n"
      "  troupe crowd export zara01.json --reassign --style tired,old --gltf zara01-tired.glb");
  cmd->callback([o] { run_export(*o); });
}

}  // namespace troupe::app
