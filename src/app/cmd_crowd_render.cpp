// troupe crowd render: a top view (or the time-track plane) of a scene as PNG (crowd_viz/render.h).
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <charconv>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "base/error.h"
#include "base/text.h"
#include "crowd/edit_ops.h"
#include "crowd/scene_json.h"
#include "crowd_viz/render.h"
#include "viz/canvas.h"

namespace troupe::app {

namespace {

struct RenderCliOptions {
  std::string scene, out, before, size = "1200x900";
  bool json = false;
  crowd_viz::CrowdRenderOptions render;
};

// "WxH" in pixels, e.g. "1200x900".
void parse_size(const std::string& s, int& w, int& h) {
  const auto x = s.find_first_of("xX");
  const auto whole = [](std::string_view t, int& v) {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
  };
  if (x == std::string::npos || !whole(std::string_view(s).substr(0, x), w) ||
      !whole(std::string_view(s).substr(x + 1), h))
    throw base::Error("crowd render: --size: expected WxH in pixels (e.g. 1200x900), got " + base::quote_token(s));
}

// Frees the drawing caches when the command ends, however it ends.
struct DrawingCachesGuard {
  DrawingCachesGuard() = default;
  DrawingCachesGuard(const DrawingCachesGuard&) = delete;
  DrawingCachesGuard& operator=(const DrawingCachesGuard&) = delete;
  ~DrawingCachesGuard() { viz::free_caches(); }
};

void run_render(RenderCliOptions o) {
  const DrawingCachesGuard guard;
  parse_size(o.size, o.render.width, o.render.height);
  const crowd::Scene scene = crowd::load_scene(o.scene);
  std::optional<crowd::Scene> before;
  if (!o.before.empty()) before = crowd::load_scene(o.before);
  if (o.render.title.empty()) {
    o.render.title = std::filesystem::path(o.scene).filename().string();
    if (!scene.source.empty()) o.render.title += " — " + scene.source;
  }
  crowd_viz::CrowdPicture pic;
  crowd_viz::write_crowd_png(scene, before ? &*before : nullptr, o.render, o.out, &pic);
  if (o.json) {
    nlohmann::json j{{"out", o.out},
                     {"view", o.render.time_view ? "time" : "top"},
                     {"width", pic.width},
                     {"height", pic.height},
                     {"characters", pic.characters},
                     {"path_points", pic.path_points},
                     {"before_characters", pic.before_characters},
                     {"obstacles", pic.obstacles},
                     {"cages", pic.cages}};
    if (o.render.collisions) {
      j["collisions"] = pic.contacts;
      j["colliding_pairs"] = pic.colliding_pairs;
      j["radius_m"] = o.render.radius;
    }
    fmt::print("{}\n", j.dump(2));
    return;
  }
  std::string extra;
  if (before) extra += fmt::format(", {} characters before", pic.before_characters);
  if (o.render.cages) extra += fmt::format(", {} cages", pic.cages);
  if (o.render.collisions)
    extra +=
        fmt::format(", {} collisions (< {:g} m) between {} pairs", pic.contacts, o.render.radius, pic.colliding_pairs);
  fmt::print("wrote {} ({}x{}, {} view): {} characters{}\n", o.out, pic.width, pic.height,
             o.render.time_view ? "time-track" : "top", pic.characters, extra);
}

}  // namespace

void register_crowd_render(CLI::App& crowd) {
  auto o = std::make_shared<RenderCliOptions>();
  auto* cmd = crowd.add_subcommand("render", "Draw a scene from above (or its time tracks) as a PNG picture.");
  cmd->add_option("scene", o->scene, "Scene file (JSON)")->required();
  cmd->add_option("--out", o->out, "PNG file to write")->required();
  cmd->add_flag("--cages", o->render.cages, "Draw the cages (space cages; time cages with --time)");
  cmd->add_flag("--time", o->render.time_view, "Draw the time-track plane (x: reference time, y: track row) instead");
  cmd->add_option("--before", o->before, "Scene drawn in light grey underneath (e.g. the scene before an edit)");
  cmd->add_flag("--collisions", o->render.collisions,
                "Mark pairs of characters closer than --radius in the same frame (top view)");
  add_number(*cmd, "--radius", o->render.radius, "Collision radius, metres",
             above(0, crowd::kMaxCollisionRadius, "a radius in metres"));
  cmd->add_option("--size", o->size, "Image size WxH, pixels (each 100..8000)")->capture_default_str();
  cmd->add_option("--title", o->render.title, "Title (default: the scene's file name and source)");
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->footer(
      "Examples:\n  troupe crowd render crossing.json --collisions --out crossing.png\n"
      "  troupe crowd render after.json --before before.json --cages --out edit.png");
  cmd->callback([o] { run_render(*o); });
}

}  // namespace troupe::app
