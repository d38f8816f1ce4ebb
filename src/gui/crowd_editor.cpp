// The crowd editor's state and commands: tools and shortcuts, the views,
// the ops behind menus, buttons and keys (undo, save, cage commands on the
// selection, collisions, export in the background), playback and autosave.
// The mouse's picking and gestures are in crowd_editor_gestures.cpp.
#include "gui/crowd_editor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/collision.h"
#include "crowd/export_scene.h"
#include "crowd/scene_json.h"
#include "crowd/time_track.h"

namespace troupe::gui {

using crowd::CageDomain;
using crowd::EditOp;

const char* tool_name(Tool t) {
  switch (t) {
    case Tool::select:
      return "select";
    case Tool::lasso:
      return "lasso";
    case Tool::cut:
      return "cut";
    case Tool::pin:
      return "pin";
  }
  return "?";
}

const std::vector<Shortcut>& shortcuts() {
  static const std::vector<Shortcut> list = {
      {"L", "lasso tool: drag around paths to make a cage (Shift: append to the selected cage, Alt: crop it)"},
      {"S / Esc", "select tool: drag a cage vertex or an enclosed path point; release snaps back"},
      {"C", "cut tool: draw a polyline across the selected cage"},
      {"P", "pin tool: click a cage vertex to pin it (Shift+click in the select tool does the same)"},
      {"U", "unpin the selected cage's vertices"},
      {"Click", "select the cage under the mouse; Ctrl+click a second one (for merge)"},
      {"M", "merge the selected cage with the second one"},
      {"T", "convert the selected cage between space and time"},
      {"Delete", "delete the selected cage"},
      {"Ctrl+C / Ctrl+V", "copy the selected cage's characters / paste them at the mouse (new ids, a new cage)"},
      {"Ctrl+D", "paste a varied duplicate at the mouse (jitter in place, timing and clip)"},
      {"[ / ]", "rotate the selected cage's contents by 15 degrees (counter-clockwise / clockwise)"},
      {", / .", "shift the selected cage's contents 1 s earlier / later"},
      {"J", "stitch: the paths ending in the selected cage walk on as those starting in the second"},
      {"R", "resolve collisions (radius in the side panel)"},
      {"K", "show the collisions (per-frame contacts closer than the radius)"},
      {"Space", "play / pause"},
      {"F", "fit the whole scene in view"},
      {"3", "3D view of the full-body characters (left drag orbits, right drag pans, wheel zooms)"},
      {"I", "show or hide the interactions (segments between walking-together partners)"},
      {"Wheel / right or middle drag", "zoom at the mouse / pan"},
      {"Ctrl+Z / Ctrl+Shift+Z", "undo / redo (Ctrl+Y redoes too)"},
      {"Ctrl+S", "save the scene (atomic)"},
      {"F1", "this help"},
  };
  return list;
}

std::string autosave_path_for(const std::string& scene_path) {
  std::string base = scene_path;
  if (base.size() > 5 && base.compare(base.size() - 5, 5, ".json") == 0) base.resize(base.size() - 5);
  return base + ".autosave.json";
}

namespace {

// The scene's time span by the time tracks (crowd/time_track.h).
double scene_duration(const crowd::Scene& s, double& start) {
  const crowd::FrameSpan span = crowd::scene_frames(s);
  if (span.count() == 0) {
    start = 0;
    return 0;
  }
  start = span.first / s.fps;
  return (span.last - span.first) / s.fps;
}

}  // namespace

namespace {

// A live drag measures eq. 4.1 at its release, not at every mouse move.
crowd::SessionOptions live(crowd::SessionOptions o) {
  o.measure_moves = false;
  return o;
}

}  // namespace

CrowdEditor::CrowdEditor(crowd::Scene scene, std::string scene_path, EditorOptions options,
                         crowd::SessionOptions session)
    : session_(std::move(scene), live(session)), path_(std::move(scene_path)), opt_(std::move(options)) {
  duration_ = scene_duration(session_.scene(), start_time_);
  time_ = start_time_;
  update_rows();
  // Until the window lays them out: the top view above the time panel, apart.
  view_.origin = {0, 0}, view_.size = {800, 600};
  time_view_.origin = {0, 600}, time_view_.size = {800, 200};
  fit_view();
}

void CrowdEditor::update_rows() {
  const crowd::Scene& s = scene();
  rows_.resize(s.characters.size());
  for (std::size_t c = 0; c < rows_.size(); ++c) rows_[c] = static_cast<int>(c);
  for (std::size_t r = 0; r < s.track_order.size(); ++r)
    rows_[static_cast<std::size_t>(s.track_order[r])] = static_cast<int>(r);
}

bool CrowdEditor::sort_tracks(crowd::TrackSort by) {
  crowd::SortTracksOp op;
  op.by = by;
  return apply(op);
}

void CrowdEditor::fit_view() {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& c : scene().characters)
    for (const Vec2& p : c.path)
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  for (const auto& o : scene().obstacles)
    for (const Vec2& p : o.polygon)
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  if (!(x0 <= x1)) x0 = y0 = -5, x1 = y1 = 5;
  view_.fit({x0, y0}, {x1, y1}, 30);
  // The 3D view: the scene's middle at hip height, from the south, above.
  camera.target = {50 * (x0 + x1), 90, 50 * (y0 + y1)};
  camera.yaw = 0, camera.pitch = 0.6;
  camera.distance = std::clamp(110 * std::max(x1 - x0, y1 - y0), OrbitCamera::kMinDistance, OrbitCamera::kMaxDistance);
  // The time panel: every track's reference times, one row each.
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  for (const auto& c : scene().characters)
    if (!c.time.empty()) t0 = std::min(t0, c.time.front()), t1 = std::max(t1, c.time.back());
  if (!(t0 < t1)) t0 = 0, t1 = 1;
  time_view_.fit({t0, -0.5}, {t1, std::max(0.5, static_cast<double>(scene().characters.size()) - 0.5)}, 12, true);
}

void CrowdEditor::changed() {
  ++revision_;
  update_rows();
  collisions_.clear();
  if (selected_ >= static_cast<int>(scene().cages.size())) selected_ = -1;
  if (second_ >= static_cast<int>(scene().cages.size()) || second_ == selected_) second_ = -1;
}

bool CrowdEditor::fail(const std::string& what) {
  message_ = what;
  error_ = true;
  return false;
}

bool CrowdEditor::report(const crowd::OpReport& r) {
  last_ = r;
  if (r.op == "move" || r.op == "drag" || r.op == "time_drag") last_update_ = r;
  if (r.op == "release") last_update_.interaction_residual_m = r.interaction_residual_m;  // measured at the release
  error_ = false;
  // Dear ImGui's default font is ASCII: no dashes or arrows in messages.
  message_ = r.op;
  if (r.op == "move" || r.op == "drag" || r.op == "time_drag")
    message_ += " - solve " + std::to_string(r.solve_ms).substr(0, 5) + " ms, path update " +
                std::to_string(r.multiply_ms).substr(0, 5) + " ms";
  if (r.snapback)
    message_ += " - snapback" + (r.snapback_algorithm.empty() ? std::string() : " (" + r.snapback_algorithm + ")") +
                ": " + std::to_string(r.violated_edges) + " edges brought back within [0.5, 2]";
  if (r.op == "resolve_collisions")
    message_ +=
        " - " + std::to_string(r.collisions_before) + " -> " + std::to_string(r.collisions_after) + " collisions";
  if (!r.note.empty()) message_ += " (" + r.note + ")";
  return true;
}

bool CrowdEditor::apply(const EditOp& op) {
  try {
    const crowd::OpReport r = session_.apply(op);
    changed();
    return report(r);
  } catch (const base::Error& e) {
    return fail(crowd::op_name(op) + ": " + e.what());
  }
}

bool CrowdEditor::undo() {
  cancel_gesture();
  if (!session_.can_undo()) return fail("nothing to undo");
  return apply(crowd::UndoOp{});
}

bool CrowdEditor::redo() {
  cancel_gesture();
  if (!session_.can_redo()) return fail("nothing to redo");
  return apply(crowd::RedoOp{});
}

bool CrowdEditor::save_as(const std::string& path) {
  try {
    crowd::save_scene(scene(), path);
  } catch (const base::Error& e) {
    return fail(std::string("save: ") + e.what());
  }
  path_ = path;
  saved_revision_ = revision_;
  message_ = "saved " + path;
  error_ = false;
  return true;
}

bool CrowdEditor::save() {
  if (path_.empty()) return fail("save: the scene has no file name (use Save as)");
  return save_as(path_);
}

bool CrowdEditor::save_edit_script(const std::string& path) {
  try {
    base::write_file_atomic(path, crowd::ops_to_json(session_.history()));
  } catch (const base::Error& e) {
    return fail(std::string("save edit script: ") + e.what());
  }
  message_ = "edit script: " + std::to_string(session_.history().size()) + " ops written to " + path;
  error_ = false;
  return true;
}

bool CrowdEditor::start_export(const std::string& bvh_dir, const std::string& gltf) {
  if (export_) return fail("export: one is running already");
  if (bvh_dir.empty() && gltf.empty()) return fail("export: name a BVH folder or a glTF file (.gltf or .glb)");
  if (opt_.data_dir.empty())
    return fail("export: no data folder with mocap/ (start with --data DIR or set TROUPE_DATA)");
  crowd::ExportRequest rq;
  rq.bvh_dir = bvh_dir, rq.gltf = gltf, rq.data_dir = opt_.data_dir;
  auto job = std::make_unique<ExportJob>();
  ExportJob* j = job.get();
  rq.progress = [j](int done, int total, long) { j->done = done, j->total = total; };
  j->result = std::async(std::launch::async, [scene = scene(), rq]() {
    const crowd::ExportResult r = crowd::export_scene(scene, rq);
    std::string files;
    for (const auto& f : r.files) files += (files.empty() ? "" : ", ") + f;
    return std::to_string(r.characters.size()) + " characters, " + std::to_string(r.frames) + " frames -> " +
           (r.files.size() > 3 ? std::to_string(r.files.size()) + " files" : files);
  });
  export_ = std::move(job);
  message_ = "export: started";
  error_ = false;
  return true;
}

bool CrowdEditor::poll_export() {
  if (!export_) return false;
  if (export_->result.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    message_ = "export: character " + std::to_string(export_->done + 1) + " of " + std::to_string(export_->total);
    error_ = false;
    return true;
  }
  try {
    message_ = "exported " + export_->result.get();
    error_ = false;
  } catch (const std::exception& e) {
    fail(std::string("export: ") + e.what());
  }
  export_.reset();
  return false;
}

bool CrowdEditor::resolve_collisions() {
  cancel_gesture();
  return apply(crowd::ResolveCollisionsOp{opt_.collision_radius});
}

void CrowdEditor::check_collisions() {
  collisions_.clear();
  try {
    for (const crowd::Collision& c : crowd::frame_contacts(scene(), opt_.collision_radius)) {
      collisions_.push_back(c.pa);
      collisions_.push_back(c.pb);
    }
  } catch (const base::Error& e) {
    fail(std::string("collisions: ") + e.what());
    return;
  }
  message_ = std::to_string(collisions_.size() / 2) + " per-frame contacts closer than " +
             std::to_string(opt_.collision_radius).substr(0, 4) + " m";
  error_ = false;
}

bool CrowdEditor::delete_selected_cage() {
  if (selected_ < 0) return fail("delete: select a cage first");
  const int gone = selected_;
  if (!apply(crowd::DeleteCageOp{gone})) return false;
  // Later cages moved down one: nothing stays selected, the second selection follows its cage.
  selected_ = -1;
  second_ = second_ > gone ? second_ - 1 : -1;
  return true;
}

bool CrowdEditor::merge_selected_cages() {
  if (selected_ < 0 || second_ < 0) return fail("merge: select a cage, then Ctrl+click a second one");
  crowd::MergeOp op;
  op.a = std::min(selected_, second_), op.b = std::max(selected_, second_);
  op.margin = opt_.margin, op.max_vertices = opt_.max_vertices;
  const bool ok = apply(op);
  if (ok) selected_ = op.a, second_ = -1;
  return ok;
}

bool CrowdEditor::convert_selected_cage() {
  if (selected_ < 0) return fail("convert: select a cage first");
  crowd::ConvertOp op;
  op.cage = selected_;
  op.to = scene().cages[static_cast<std::size_t>(selected_)].domain == CageDomain::space ? CageDomain::time
                                                                                         : CageDomain::space;
  op.max_vertices = opt_.max_vertices;
  return apply(op);
}

bool CrowdEditor::copy_selected_cage() {
  if (selected_ < 0) return fail("copy: select a cage first");
  return apply(crowd::CopyOp{selected_, {}});
}

bool CrowdEditor::paste_at_mouse(bool vary) {
  const crowd::GroupClip& clip = session_.clipboard();
  if (clip.characters.empty()) return fail("paste: copy a cage first (Ctrl+C)");
  crowd::GroupTransform t;
  t.offset = view_.to_world(last_px_) - clip.centroid();
  bool ok = false;
  if (vary) {
    crowd::DuplicateWithVariationOp op;
    op.transform = t;
    op.variation = {0.3, 0.5, true, revision_};
    ok = apply(op);
  } else {
    ok = apply(crowd::PasteOp{t});
  }
  if (ok) selected_ = static_cast<int>(scene().cages.size()) - 1, second_ = -1;
  return ok;
}

bool CrowdEditor::rotate_selected_cage(double degrees) {
  if (selected_ < 0) return fail("rotate: select a cage first");
  crowd::TransformOp op;
  op.cage = selected_;
  op.transform.rotation_deg = degrees;
  return apply(op);
}

bool CrowdEditor::shift_selected_cage_in_time(double seconds) {
  if (selected_ < 0) return fail("time shift: select a cage first");
  crowd::TransformOp op;
  op.cage = selected_;
  op.transform.time_offset = seconds;
  return apply(op);
}

bool CrowdEditor::stitch_selected_cages() {
  if (selected_ < 0 || second_ < 0)
    return fail("stitch: select the cage where paths end, then Ctrl+click the one where they start");
  return apply(crowd::StitchOp{selected_, second_, 1.0});
}

bool CrowdEditor::unpin_selected_cage() {
  if (selected_ < 0) return fail("unpin: select a cage first");
  return apply(crowd::UnpinOp{selected_});
}

std::vector<Vec2> CrowdEditor::pinned_points() const {
  std::vector<Vec2> out;
  for (const auto& [cage, at] : session_.pins()) {
    if (cage < 0 || cage >= static_cast<int>(scene().cages.size())) continue;
    const auto& shape = scene().cages[static_cast<std::size_t>(cage)];
    if (shape.domain != CageDomain::space) continue;
    if (at.is_vertex()) {
      if (at.vertex < static_cast<int>(shape.boundary.size()))
        out.push_back(shape.boundary[static_cast<std::size_t>(at.vertex)]);
    } else {
      for (const auto& c : scene().characters)
        if (c.id == at.character && at.index >= 0 && at.index < static_cast<int>(c.path.size()))
          out.push_back(c.path[static_cast<std::size_t>(at.index)]);
    }
  }
  return out;
}

std::vector<std::pair<int, Vec2>> CrowdEditor::characters_now() const {
  std::vector<std::pair<int, Vec2>> out;
  const crowd::Scene& s = scene();
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    Vec2 p;
    if (crowd::position_at_time(s.characters[c], time_, p)) out.emplace_back(static_cast<int>(c), p);
  }
  return out;
}

void CrowdEditor::advance(double seconds) {
  if (!playing || duration_ <= 0) return;
  time_ += seconds * speed;
  if (time_ > start_time_ + duration_) time_ = start_time_ + std::fmod(time_ - start_time_, duration_);
}

void CrowdEditor::set_time(double t) { time_ = std::clamp(t, start_time_, start_time_ + duration_); }

bool CrowdEditor::tick(double now_s) {
  if (opt_.autosave_path.empty() || opt_.autosave_interval_s <= 0) return false;
  if (!last_autosave_s_) {
    last_autosave_s_ = now_s;
    return false;
  }
  if (now_s - *last_autosave_s_ < opt_.autosave_interval_s || revision_ == autosaved_revision_ || session_.drag_open())
    return false;
  try {
    crowd::save_scene(scene(), opt_.autosave_path);
  } catch (const base::Error& e) {
    fail(std::string("autosave: ") + e.what());
    return false;
  }
  last_autosave_s_ = now_s;
  autosaved_revision_ = revision_;
  return true;
}

bool CrowdEditor::key(const std::string& chord) {
  if (chord == "ctrl+z") return undo(), true;
  if (chord == "ctrl+shift+z" || chord == "ctrl+y") return redo(), true;
  if (chord == "ctrl+s") return save(), true;
  if (chord == "l") return set_tool(Tool::lasso), true;
  if (chord == "s" || chord == "escape") return set_tool(Tool::select), true;
  if (chord == "c") return set_tool(Tool::cut), true;
  if (chord == "p") return set_tool(Tool::pin), true;
  if (chord == "u") return unpin_selected_cage(), true;
  if (chord == "m") return merge_selected_cages(), true;
  if (chord == "t") return convert_selected_cage(), true;
  if (chord == "delete") return delete_selected_cage(), true;
  if (chord == "ctrl+c") return copy_selected_cage(), true;
  if (chord == "ctrl+v") return paste_at_mouse(false), true;
  if (chord == "ctrl+d") return paste_at_mouse(true), true;
  if (chord == "[") return rotate_selected_cage(15), true;
  if (chord == "]") return rotate_selected_cage(-15), true;
  if (chord == ",") return shift_selected_cage_in_time(-1), true;
  if (chord == ".") return shift_selected_cage_in_time(1), true;
  if (chord == "j") return stitch_selected_cages(), true;
  if (chord == "r") return resolve_collisions(), true;
  if (chord == "k") return check_collisions(), true;
  if (chord == "space") return playing = !playing, true;
  if (chord == "f") return fit_view(), true;
  if (chord == "3") return show_3d = !show_3d, true;
  if (chord == "i") return show_interactions = !show_interactions, true;
  return false;
}

}  // namespace troupe::gui
