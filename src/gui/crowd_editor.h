// The crowd editor's state and behaviour without any window or OpenGL
// (docs/gui.md): the scene under an EditSession, the top view's
// camera, the tools, and what each mouse and key event does. Every edit
// goes through the session as the same JSON op `troupe crowd edit`
// replays (a drag: "drag" with one step and "release": false at the first
// mouse move, one "move" per further mouse move, "release" at the button's
// release), so the session's history is the edit script of what the user
// did. The window (crowd_editor_app.cpp) only draws this state and feeds
// it events; tests drive it directly.
#pragma once

#include <atomic>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "crowd/edit_session.h"
#include "crowd/scene.h"
#include "crowd/track_order.h"
#include "gui/orbit_camera.h"
#include "gui/view2d.h"

namespace troupe::gui {

enum class Tool { select, lasso, cut, pin };
const char* tool_name(Tool t);

struct EditorOptions {
  double margin = 0.5;              // cage margin around the lassoed points, metres
  int max_vertices = 30;            // cage vertices at most
  double collision_radius = 0.5;    // r for "resolve collisions", metres
  double pick_radius_px = 10;       // how near the mouse a vertex or point must be to be picked, pixels
  double autosave_interval_s = 30;  // ≤ 0: no autosave
  std::string autosave_path;        // side file ("" : no autosave)
  std::string data_dir;             // with mocap/, for the full-body export ("" : export paths only)
};

// One keyboard shortcut, for the help panel and the docs.
struct Shortcut {
  const char* keys;
  const char* what;
};
const std::vector<Shortcut>& shortcuts();

// Mouse buttons as GLFW numbers them.
enum MouseButton { kLeft = 0, kRight = 1, kMiddle = 2 };
// Modifier bits as GLFW's.
enum Modifier { kShift = 1, kCtrl = 2, kAlt = 4 };

class CrowdEditor {
 public:
  CrowdEditor(crowd::Scene scene, std::string scene_path, EditorOptions options = {},
              crowd::SessionOptions session = {});

  // ---- input, window pixels (x right, y down) ----
  void mouse_down(Vec2 px, int button, int mods = 0);
  void mouse_move(Vec2 px);
  void mouse_up(Vec2 px, int button);
  void scroll(Vec2 px, double clicks);  // > 0 zooms in
  // A key chord: "ctrl+z", "ctrl+shift+z", "ctrl+s", "delete", "l", … (see
  // shortcuts()). False when nothing is bound to it.
  bool key(const std::string& chord);

  // ---- commands (menus, buttons, keys) ----
  void set_tool(Tool t) {
    tool_ = t;
    cancel_gesture();
  }
  Tool tool() const { return tool_; }
  bool undo();
  bool redo();
  bool save();  // the scene to its path, atomically
  bool save_as(const std::string& path);
  bool save_edit_script(const std::string& path);
  bool resolve_collisions();
  bool delete_selected_cage();
  bool merge_selected_cages();
  bool convert_selected_cage();  // space → time (or back)
  bool unpin_selected_cage();
  // Clip operations (crowd/group_clip.h): copy the selected cage's
  // characters; paste them (or a varied duplicate) with their centroid at
  // the mouse, which selects the new cage; rotate the selected cage's
  // contents about their centre or shift them in time; stitch the selected
  // cage's path ends to the second cage's path starts.
  bool copy_selected_cage();
  bool paste_at_mouse(bool vary = false);
  bool rotate_selected_cage(double degrees);
  bool shift_selected_cage_in_time(double seconds);
  bool stitch_selected_cages();
  void fit_view();  // the whole scene in the top view, all tracks in the time panel
  bool sort_tracks(crowd::TrackSort by);
  // The time-track panel (x: reference time, s; y: the track's row): shown
  // or not; when shown, events inside time_view()'s canvas act on time cages.
  bool show_time_tracks = true;
  // The 3D view of the full-body characters in place of the top view (key
  // 3): left drag orbits, right or middle drag pans, the wheel zooms.
  bool show_3d = false;
  // The spatial interactions (eq. 4.1) drawn as segments between the two
  // partners' points (key I).
  bool show_interactions = true;
  OrbitCamera camera;  // cm, Y up; scene x, y → X, Z
  // Full-body export of the current scene in the background (a copy of
  // it): one BVH per character into `bvh_dir` and/or all as `gltf`
  // ("" : not). False when one is running already or nothing is asked.
  bool start_export(const std::string& bvh_dir, const std::string& gltf);
  // Call once per frame: reports progress in message() and the result when
  // done. True while an export runs.
  bool poll_export();
  // Applies an op (as the command line would); false and message() on failure.
  bool apply(const crowd::EditOp& op);

  // ---- playback ----
  void advance(double seconds);  // moves the current time when playing
  void set_time(double t);       // seconds of scene time (frame / fps)
  double time() const { return time_; }
  double duration() const { return duration_; }
  double start_time() const { return start_time_; }
  bool playing = false;
  double speed = 1.0;

  // ---- autosave ----
  // Call once per frame with a monotonic clock (seconds). Writes the scene
  // to the side file when it changed and the interval has passed since the
  // last autosave. Returns whether it wrote.
  bool tick(double now_s);

  // ---- what the window draws ----
  const crowd::Scene& scene() const { return session_.scene(); }
  const crowd::EditSession& session() const { return session_; }
  std::uint64_t revision() const { return revision_; }  // changes whenever the scene does
  View2D& view() { return view_; }
  const View2D& view() const { return view_; }
  View2D& time_view() { return time_view_; }
  const View2D& time_view() const { return time_view_; }
  const View2D& view_of(crowd::CageDomain d) const { return d == crowd::CageDomain::space ? view_ : time_view_; }
  // Row of each character's time track (Scene::track_row for all), updated with the scene.
  const std::vector<int>& track_rows() const { return rows_; }
  crowd::CageDomain stroke_domain() const { return domain_; }
  // A time track being dragged to another row (select tool, in the time
  // panel, off any cage vertex): its character and the row it would go to;
  // −1 when none.
  int dragged_track() const { return gesture_ == Gesture::track ? track_char_ : -1; }
  int dragged_track_row() const { return track_row_; }
  const std::vector<Vec2>& stroke() const { return stroke_; }  // lasso or cut polyline in progress (world)
  int selected_cage() const { return selected_; }
  int second_cage() const { return second_; }
  int hovered_vertex() const { return hover_vertex_; }  // of hovered_cage()
  int hovered_cage() const { return hover_cage_; }
  bool dragging() const { return session_.drag_open(); }
  // Pins of the current state, as world points (for drawing).
  std::vector<Vec2> pinned_points() const;
  const crowd::OpReport& last_report() const { return last_; }
  // The report of the last drag or mouse move of a drag (its solve and path update times).
  const crowd::OpReport& last_update() const { return last_update_; }
  const std::string& message() const { return message_; }
  bool message_is_error() const { return error_; }
  const std::string& scene_path() const { return path_; }
  bool modified() const { return revision_ != saved_revision_; }
  // Per-frame positions of the characters at time(): (character index, position).
  std::vector<std::pair<int, Vec2>> characters_now() const;
  // Per-frame contacts of the last collision check (closer than the radius), world points.
  const std::vector<Vec2>& collision_points() const { return collisions_; }
  void check_collisions();
  // Per mouse move of every drag so far: the whole edit update (the move
  // op: solve, path update, writing the points), milliseconds.
  const std::vector<double>& move_ms() const { return move_ms_; }
  const std::vector<double>& solve_ms() const { return solve_ms_; }
  const std::vector<double>& multiply_ms() const { return multiply_ms_; }

 private:
  enum class Gesture { none, pending_drag, dragging, stroke, pan, orbit3d, pan3d, track };
  void cancel_gesture();
  void changed();
  bool pick_vertex(Vec2 px, crowd::CageDomain domain, int& cage, int& vertex) const;
  bool pick_point(Vec2 px, int cage, long& id, int& index) const;
  int cage_at(Vec2 world, crowd::CageDomain domain) const;
  crowd::CageDomain domain_at(Vec2 px) const;
  void update_rows();
  void finish_stroke(int mods);
  bool report(const crowd::OpReport& r);
  bool fail(const std::string& what);

  crowd::EditSession session_;
  std::string path_;
  EditorOptions opt_;
  View2D view_, time_view_;
  std::vector<int> rows_;
  crowd::CageDomain domain_ = crowd::CageDomain::space;  // of the gesture in progress
  Tool tool_ = Tool::select;
  Gesture gesture_ = Gesture::none;
  int stroke_mods_ = 0;
  int track_char_ = -1, track_row_ = -1;
  int row_at(Vec2 px) const;  // the time panel's row under a pixel, clamped to the tracks
  std::vector<Vec2> stroke_;
  Vec2 last_px_{};
  // The handle a pending or open drag holds, and where it sits relative to the mouse.
  int drag_cage_ = -1;
  crowd::HandleSpec drag_handle_;
  Vec2 drag_offset_{};
  int selected_ = -1, second_ = -1;
  int hover_cage_ = -1, hover_vertex_ = -1;
  std::uint64_t revision_ = 1, saved_revision_ = 1, autosaved_revision_ = 1;
  std::optional<double> last_autosave_s_;
  crowd::OpReport last_, last_update_;
  std::string message_;
  bool error_ = false;
  double time_ = 0, duration_ = 0, start_time_ = 0;
  std::vector<Vec2> collisions_;
  std::vector<double> move_ms_, solve_ms_, multiply_ms_;
  struct ExportJob {
    std::atomic<int> done{0}, total{0};
    std::future<std::string> result;  // what was written, or throws
  };
  std::unique_ptr<ExportJob> export_;
};

// The autosave side file of a scene file: "<scene>.autosave.json".
std::string autosave_path_for(const std::string& scene_path);

}  // namespace troupe::gui
