// troupe crowd import: scenes from real pedestrian trajectories.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/crowd_clip_options.h"
#include "base/error.h"
#include "crowd/clip_variety.h"
#include "crowd/import.h"
#include "crowd/locomotion.h"
#include "crowd/scene_json.h"
#include "motion/data_folder.h"

namespace troupe::app {

namespace fs = std::filesystem;

namespace {

struct ImportCliOptions {
  std::string file, groups, out;
  bool no_groups = false;
  bool no_clips = false;
  std::string data;  // --data: where the locomotion clips are
  bool json = false;
  crowd::ImportOptions import;
  ClipCliOptions clips;
};

void run_import(const ImportCliOptions& o) {
  crowd::ImportOptions io = o.import;
  // groups.txt beside an obsmat.txt is used unless --groups or --no-groups says otherwise.
  bool groups_found_beside = false;
  if (!o.no_groups) {
    if (!o.groups.empty()) {
      io.groups_path = o.groups;
    } else {
      const fs::path beside = fs::path(o.file).parent_path() / "groups.txt";
      std::error_code ec;
      if (fs::is_regular_file(beside, ec)) {
        io.groups_path = beside.string();
        groups_found_beside = true;
      }
    }
  }
  // The clip options are checked before anything is read.
  const crowd::LocomotionOptions library_opts = library_options(o.clips, "crowd import");
  const crowd::ClipChoiceOptions choice = choice_options(o.clips, "crowd import");
  crowd::ImportReport rep;
  crowd::Scene scene = crowd::import_trajectories(o.file, io, &rep);
  // Characters without a clip get a locomotion clip matched to their speed and turn rate, varied among
  // neighbours (crowd/clip_variety.h).
  std::string clip_note;
  int clips_assigned = 0;
  nlohmann::json clip_json;
  if (!o.no_clips) {
    std::optional<crowd::LocomotionLibrary> library;
    try {
      library = crowd::load_locomotion_library(motion::locate_data_folder(o.data).path, library_opts);
    } catch (const base::Error& e) {
      if (styles_given(o.clips)) throw;  // styles asked for cannot be had
      fmt::print(stderr, "warning: no locomotion clips assigned (characters keep an empty clip): {}\n", e.what());
    }
    if (library) {
      ClipOutcome outcome;
      outcome.report = crowd::choose_clips(scene, *library, choice);
      outcome.chosen = true;
      outcome.library = &*library;
      outcome.summary = crowd::summarize_clips(scene, &*library);
      clips_assigned = outcome.report.assigned;
      clip_note = clip_summary_text(outcome);
      clip_json = clip_summary_json(outcome);
    }
  }
  crowd::save_scene(scene, o.out);
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  int first = std::numeric_limits<int>::max(), last = std::numeric_limits<int>::min();
  for (const auto& c : scene.characters) {
    for (const auto& p : c.path) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    first = std::min(first, c.start_frame);
    last = std::max(last, c.start_frame + static_cast<int>(c.path.size()) - 1);
  }
  const double seconds = (last - first + 1) / scene.fps;
  if (o.json) {
    nlohmann::json j{{"out", o.out},
                     {"format", rep.format},
                     {"columns", rep.columns},
                     {"times_in_seconds", rep.times_in_seconds},
                     {"source_rate", rep.source_rate},
                     {"homography", rep.homography},
                     {"characters", scene.characters.size()},
                     {"path_points", scene.path_points()},
                     {"spatial_interactions", scene.spatial.size()},
                     {"temporal_interactions", scene.temporal.size()},
                     {"fps", scene.fps},
                     {"source_fps", rep.source_fps},
                     {"seconds", seconds},
                     {"observations", rep.observations},
                     {"pedestrians", rep.pedestrians},
                     {"dropped", rep.dropped},
                     {"groups", rep.groups},
                     {"skipped_apart", rep.apart},
                     {"skipped_standing", rep.standing},
                     {"groups_file", io.groups_path},
                     {"clips_assigned", clips_assigned},
                     {"clips", clip_json},
                     {"bounds_m", {x0, y0, x1, y1}}};
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  const std::string header = rep.columns.empty() ? "" : fmt::format(", header columns {}", rep.columns);
  const std::string timing = rep.times_in_seconds
                                 ? std::string("times in seconds")
                                 : fmt::format("frame numbers at {:g} fps ({})", rep.source_fps, rep.source_rate);
  const std::string pixels = rep.homography.empty() ? "" : fmt::format(", pixels mapped by {}", rep.homography);
  fmt::print("{}: {} observations ({}{}, {}{}) of {} pedestrians\n", o.file, rep.observations, rep.format, header,
             timing, pixels, rep.pedestrians);
  if (!io.groups_path.empty())
    fmt::print(
        "groups: {}{}: {} groups -> {} walking-together interactions in space and {} in time{}\n"
        "  (every {:g} s of a pair; skipped: {} with the pair over {:g} m apart, {} with one slower than {:g} m/s)\n",
        io.groups_path, groups_found_beside ? " (found beside it; --no-groups to skip)" : "", rep.groups,
        scene.spatial.size(), scene.temporal.size(),
        rep.group_members_missing ? fmt::format(" ({} group ids without a pedestrian)", rep.group_members_missing) : "",
        o.import.interaction_interval_s, rep.apart, o.import.together_within_m, rep.standing,
        o.import.min_walking_speed);
  if (!clip_note.empty()) fmt::print("{}", clip_note);
  fmt::print("wrote {}: {} characters, {} path points at {:g} fps, {:.1f} s, {:.1f} x {:.1f} m{}\n", o.out,
             scene.characters.size(), scene.path_points(), scene.fps, seconds, x1 - x0, y1 - y0,
             rep.dropped ? fmt::format(" ({} seen too briefly dropped)",
                                       rep.dropped == 1 ? std::string("1 pedestrian")
                                                        : fmt::format("{} pedestrians", rep.dropped))
                         : "");
}

}  // namespace

void register_crowd(CLI::App& app) {
  auto* crowd = app.add_subcommand("crowd", "Crowd animation editing (thesis chapter 4).");
  crowd->require_subcommand(1);
  auto o = std::make_shared<ImportCliOptions>();
  auto* cmd = crowd->add_subcommand(
      "import",
      "Make a scene from pedestrian trajectories: ETH/UCY obsmat.txt, frame id x y text (TrajNet, Social-GAN, "
      "OpenTraj) or CSV (id,frame,x,y, or a header naming the columns).");
  cmd->add_option("file", o->file,
                  "Trajectory file; the format is told from its first data line: commas: CSV; else 8 fields: "
                  "obsmat; 4 fields: frame id x y")
      ->required();
  cmd->add_option("--groups", o->groups,
                  "groups.txt of pedestrians walking together (default: groups.txt beside FILE, if any)");
  cmd->add_flag("--no-groups", o->no_groups, "Make no walking-together interactions");
  add_number(*cmd, "--fps", o->import.fps, "Scene frame rate", above(0, 1000, "a scene frame rate"));
  cmd->add_option("--source-fps", o->import.source_fps,
                  "Frames per second of the file's frame numbers, for the formats that do not carry it: obsmat "
                  "and frame id x y text (default: their most common frame step is 0.4 s) and CSV with a frame "
                  "column (default: --fps); not for a CSV time column in seconds")
      ->check(between(0, 10000, "a frame rate of the file's frame numbers (0: automatic)"));
  cmd->add_option("--homography", o->import.homography_path,
                  "H.txt: 3x3 matrix mapping the file's positions from image pixels to metres, "
                  "[X Y W] = H [x y 1], (X/W, Y/W); any format (ETH's H.txt takes (row, column) pixels)");
  add_number(*cmd, "--interval", o->import.interaction_interval_s, "Seconds between walking-together interactions",
             above(0, 3600, "an interval in seconds"));
  add_number(*cmd, "--together-within", o->import.together_within_m,
             "Metres: group members further apart get no interaction at that moment",
             above(0, 1000, "a distance in metres"));
  add_number(*cmd, "--min-speed", o->import.min_walking_speed,
             "m/s: nor when either walks slower (a standing partner has no heading for eq. 4.1's frame)",
             between(0, 100, "a speed in m/s"));
  cmd->add_option("--clip", o->import.clip, "Locomotion clip every character plays (path relative to the data folder)");
  cmd->add_flag("--no-clips", o->no_clips,
                "Leave the characters' clips empty (default: a locomotion clip matched to each one's speed and turn "
                "rate, varied among neighbours)");
  cmd->add_option("--data", o->data,
                  "Data folder with mocap/ for the clips (default: $TROUPE_DATA, then ../shared/data)");
  add_clip_options(*cmd, o->clips);
  cmd->add_option("--out", o->out, "Scene file to write (JSON)")->required();
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->footer(
      "Examples:\n"
      "  troupe crowd import ../shared/data/crowd/ucy/students03/obsmat.txt --out students03.json\n"
      "  troupe crowd import biwi_hotel.txt --out hotel.json              # frame id x y, frames every 0.4 s\n"
      "  troupe crowd import tracks.csv --source-fps 25 --out tracks.json  # id,frame,x,y at 25 fps\n"
      "  troupe crowd import agents.csv --out agents.json                  # header agent_id,t,pos_x,pos_y\n"
      "  troupe crowd import pixels.txt --homography H.txt --out s.json    # positions in image pixels");
  cmd->callback([o] { run_import(*o); });
  register_crowd_generate(*crowd);
  register_crowd_render(*crowd);
  register_crowd_export(*crowd);
  register_crowd_edit(*crowd);
  register_crowd_bench(*crowd);
  register_crowd_clips(*crowd);
}

}  // namespace troupe::app
