// troupe info FILE.bvh [--json]
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <memory>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "motion/bvh.h"
#include "motion/clip_stats.h"

namespace troupe::app {

namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
};

void run_info(const InfoOptions& o) {
  const motion::Clip clip = motion::read_bvh_file(o.file);
  const motion::ClipStats s = motion::clip_stats(clip);
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.file;
    j["joints"] = s.joints;
    j["end_sites"] = s.end_sites;
    j["channels"] = s.channels;
    j["frames"] = s.frames;
    j["fps"] = s.fps;
    j["duration_s"] = s.duration_s;
    j["height"] = s.height;
    j["ground"] = {
        {"min_x", s.ground_min_x}, {"max_x", s.ground_max_x}, {"min_z", s.ground_min_z}, {"max_z", s.ground_max_z}};
    j["root_path_length"] = s.root_path_length;
    nlohmann::json names = nlohmann::json::array();
    for (const auto& jt : clip.skeleton.joints())
      names.push_back(
          {{"name", jt.name}, {"parent", jt.parent < 0 ? std::string() : clip.skeleton.joint(jt.parent).name}});
    j["joint_names"] = std::move(names);
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("file      {}\n", o.file);
  fmt::print("joints    {} (+{} end sites), {} channels per frame\n", s.joints, s.end_sites, s.channels);
  fmt::print("frames    {} at {:.6g} fps ({:.2f} s)\n", s.frames, s.fps, s.duration_s);
  if (s.frames > 0) {
    fmt::print("height    {:.1f} (first frame, highest minus lowest point)\n", s.height);
    fmt::print("ground    x {:.1f} .. {:.1f}, z {:.1f} .. {:.1f} ({:.1f} x {:.1f}); root travels {:.1f}\n",
               s.ground_min_x, s.ground_max_x, s.ground_min_z, s.ground_max_z, s.ground_max_x - s.ground_min_x,
               s.ground_max_z - s.ground_min_z, s.root_path_length);
  }
  std::string chain;
  for (const auto& jt : clip.skeleton.joints()) {
    if (!chain.empty()) chain += ", ";
    chain += jt.name;
  }
  fmt::print("skeleton  {}\n", chain);
}

}  // namespace

void register_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "Summarise a BVH file: joints, frames, fps, duration, height, ground extent.");
  cmd->add_option("file", o->file, "BVH file to read")->required();
  cmd->add_flag("--json", o->json, "Print one JSON object (keys joints, frames, fps, duration_s, height, ...)");
  cmd->footer("Example:\n  troupe info ../shared/data/mocap/bandai1/dataset-1_walk_normal_001.bvh --json");
  cmd->callback([o] { run_info(*o); });
}

}  // namespace troupe::app
