// troupe crowd generate: deterministic benchmark scenes (src/crowd/generate.h).
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "base/error.h"
#include "base/text.h"
#include "crowd/generate.h"
#include "crowd/proximity.h"
#include "crowd/scene_json.h"

namespace troupe::app {

namespace {

struct GenerateCliOptions {
  std::string kind, out;
  bool json = false;
  crowd::GenerateOptions generate;
};

// The crossing scene is made to collide: say how much (the radius of `troupe crowd render --collisions`).
constexpr double kCollisionRadius = 0.5;

void run_generate(const GenerateCliOptions& o) {
  const auto kind = crowd::parse_generated_kind(o.kind);
  if (!kind)
    throw base::Error("crowd generate: unknown scene kind " + base::quote_token(o.kind) +
                      " (expected one of: " + crowd::generated_kind_names() + ")");
  const crowd::Scene scene = crowd::generate_scene(*kind, o.generate);
  crowd::save_scene(scene, o.out);

  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  int frames = 0;
  for (const auto& c : scene.characters) {
    for (const auto& p : c.path)
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    frames = std::max(frames, c.start_frame + static_cast<int>(c.path.size()));
  }
  const double seconds = frames / scene.fps;
  const auto contacts = crowd::find_contacts(scene, kCollisionRadius);
  const std::size_t pairs = crowd::colliding_pairs(contacts);
  if (o.json) {
    nlohmann::json j{{"out", o.out},
                     {"kind", o.kind},
                     {"seed", o.generate.seed},
                     {"fps", scene.fps},
                     {"characters", scene.characters.size()},
                     {"path_points", scene.path_points()},
                     {"spatial_interactions", scene.spatial.size()},
                     {"temporal_interactions", scene.temporal.size()},
                     {"obstacles", scene.obstacles.size()},
                     {"seconds", seconds},
                     {"colliding_pairs", pairs},
                     {"collision_radius_m", kCollisionRadius},
                     {"bounds_m", {x0, y0, x1, y1}}};
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("{} (seed {}): {} characters, {} path points at {:g} fps, {:.1f} s, {:.1f} x {:.1f} m\n", o.kind,
             o.generate.seed, scene.characters.size(), scene.path_points(), scene.fps, seconds, x1 - x0, y1 - y0);
  fmt::print("interactions: {} in space, {} in time; {} obstacles; {} pairs of characters closer than {:g} m\n",
             scene.spatial.size(), scene.temporal.size(), scene.obstacles.size(), pairs, kCollisionRadius);
  fmt::print("wrote {}\n", o.out);
}

}  // namespace

void register_crowd_generate(CLI::App& crowd) {
  auto o = std::make_shared<GenerateCliOptions>();
  auto* cmd = crowd.add_subcommand("generate",
                                   "Make a deterministic benchmark scene (thesis table 4.2, fig. 4.8, a dense group).");
  std::string kinds = "Kind of scene:";
  for (const auto& k : crowd::generated_kinds()) kinds += fmt::format("\n  {:<12} {}", k.name, k.description);
  cmd->add_option("kind", o->kind, kinds)->required();
  cmd->add_option("--out", o->out, "Scene file to write (JSON)")->required();
  add_number(*cmd, "--fps", o->generate.fps, "Scene frame rate (the table-4.2 kinds keep their path point counts)",
             between(1, 1000, "a scene frame rate"));
  cmd->add_option("--seed", o->generate.seed, "Seed of the random layout, speeds and wander")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->footer("Example:\n  troupe crowd generate crossing --out crossing.json");
  cmd->callback([o] { run_generate(*o); });
}

}  // namespace troupe::app
