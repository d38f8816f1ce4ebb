#include "crowd/export_scene.h"

#include "base/error.h"
#include "crowd/export_bvh.h"
#include "crowd/export_csv.h"
#include "crowd/export_gltf.h"
#include "crowd/time_track.h"

namespace troupe::crowd {

const LocomotionClip& ClipSource::get(const std::string& path) {
  auto it = clips_.find(path);
  if (it == clips_.end()) it = clips_.emplace(path, load_locomotion_clip(data_dir_, path)).first;
  return it->second;
}

const LocomotionLibrary& ClipSource::library() {
  if (!library_) library_ = std::make_unique<LocomotionLibrary>(load_locomotion_library(data_dir_));
  return *library_;
}

ExportResult export_scene(const Scene& scene, const ExportRequest& rq) {
  if (rq.bvh_dir.empty() && rq.gltf.empty() && rq.csv.empty())
    throw base::Error("export: nothing to export; name a BVH folder, a glTF file (.gltf or .glb) or a CSV file");
  if (!rq.gltf.empty()) gltf_container_for(rq.gltf);  // a bad name is refused before anything is written
  std::vector<int> selected = rq.characters;
  if (selected.empty())
    for (int c = 0; c < static_cast<int>(scene.characters.size()); ++c) selected.push_back(c);
  for (const int c : selected)
    if (c < 0 || c >= static_cast<int>(scene.characters.size()))
      throw base::Error("export: no character " + std::to_string(c) + " (the scene has " +
                        std::to_string(scene.characters.size()) + ")");

  ExportResult out;
  if (!rq.bvh_dir.empty() || !rq.gltf.empty()) {
    ClipSource source(rq.data_dir);
    std::vector<motion::Clip> bodies;  // kept for the glTF
    std::vector<GltfCharacter> gc;
    for (std::size_t n = 0; n < selected.size(); ++n) {
      Character ch = scene.characters[static_cast<std::size_t>(selected[n])];
      if (rq.progress) rq.progress(static_cast<int>(n), static_cast<int>(selected.size()), ch.id);
      ExportedCharacter r;
      r.id = ch.id;
      if (ch.clip.empty()) {
        const LocomotionClip& m = source.library().closest(character_speed(ch, scene.fps));
        ch.clip = m.path;
        ch.heading_offset_deg = m.facing_offset_deg;
        r.matched_here = true;
      }
      r.clip = ch.clip;
      motion::Clip body = synthesize_full_body(ch, scene.fps, source.get(ch.clip), rq.full_body, &r.report);
      out.frames += body.frame_count();
      const bool shown = body.frame_count() > 0;  // its time track spans a scene frame
      if (!shown) ++out.without_frames;
      if (shown && !rq.bvh_dir.empty()) out.files.push_back(save_character_bvh(body, ch.id, rq.bvh_dir));
      if (shown && !rq.gltf.empty()) {
        gc.push_back({ch.id, r.report.first_frame, nullptr});
        bodies.push_back(std::move(body));
      }
      out.characters.push_back(std::move(r));
    }
    if (!rq.gltf.empty()) {
      if (gc.empty()) throw base::Error("export: no character is in any scene frame, nothing to put in " + rq.gltf);
      for (std::size_t n = 0; n < gc.size(); ++n) gc[n].clip = &bodies[n];
      save_gltf(gc, scene.fps, rq.gltf);
      out.files.push_back(rq.gltf);
    }
  }
  if (!rq.csv.empty()) {
    save_paths_csv(scene, rq.csv, selected);
    for (const int c : selected)
      out.csv_rows += scene_frames(scene.characters[static_cast<std::size_t>(c)], scene.fps).count();
    out.files.push_back(rq.csv);
  }
  return out;
}

}  // namespace troupe::crowd
