#include "crowd/export_scene.h"

#include "base/error.h"
#include "crowd/export_bvh.h"
#include "crowd/export_csv.h"
#include "crowd/export_gltf.h"
#include "crowd/time_track.h"

namespace troupe::crowd {

const LocomotionClip& ClipSource::get(const std::string& path) {
  if (library_)
    if (const LocomotionClip* c = library_->find(path)) return *c;
  auto it = clips_.find(path);
  if (it == clips_.end()) it = clips_.emplace(path, load_locomotion_clip(data_dir_, path)).first;
  return it->second;
}

const LocomotionLibrary& ClipSource::library() {
  if (!library_) library_ = std::make_unique<LocomotionLibrary>(load_locomotion_library(data_dir_, options_));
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
    ClipSource source(rq.data_dir, rq.library);
    // The clips of those without (all, with reassign), chosen over the whole scene so that
    // neighbours differ as they would in it.
    const Scene* with_clips = &scene;
    Scene chosen;
    bool choose = rq.reassign;
    for (const int c : selected) choose = choose || scene.characters[static_cast<std::size_t>(c)].clip.empty();
    if (choose) {
      chosen = scene;
      ClipChoiceOptions co = rq.choice;
      co.replace = rq.reassign;
      out.choice = choose_clips(chosen, source.library(), co);
      out.chosen = true;
      with_clips = &chosen;
    }
    if (source.library_loaded()) {
      out.library_clips = static_cast<int>(source.library().clips.size());
      out.library_skipped = static_cast<int>(source.library().skipped.size());
      out.library_load_s = source.library().load_seconds;
    }
    out.clips = summarize_clips(*with_clips, source.library_loaded() ? &source.library() : nullptr, selected);
    std::vector<motion::Clip> bodies;  // kept for the glTF
    std::vector<GltfCharacter> gc;
    for (std::size_t n = 0; n < selected.size(); ++n) {
      const auto c = static_cast<std::size_t>(selected[n]);
      const Character& ch = with_clips->characters[c];
      if (rq.progress) rq.progress(static_cast<int>(n), static_cast<int>(selected.size()), ch.id);
      ExportedCharacter r;
      r.id = ch.id;
      r.matched_here = rq.reassign || scene.characters[c].clip.empty();
      r.clip = ch.clip;
      r.clip_phase_s = ch.clip_phase_s;
      const LocomotionClip& main = source.get(ch.clip);
      // A region asking for another gait (the Racing Track's low ceiling): blend to a clip of it there.
      const GaitBlend blend = any_gait(scene.regions)
                                  ? region_gait_blend(ch, scene.fps, scene.regions, source.library(), main)
                                  : GaitBlend{};
      if (blend.clip != nullptr) r.gait_clip = blend.clip->path;
      motion::Clip body =
          synthesize_full_body(ch, scene.fps, main, rq.full_body, &r.report, blend.clip != nullptr ? &blend : nullptr);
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
