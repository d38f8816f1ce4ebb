// The crowd editor's mouse: picking cage vertices, path points and cages
// under the pointer, and the gestures of each tool (select and drag, lasso,
// cut, pin, pan, the 3D orbit, moving a time track) from button down to
// button up, each turned into the session's ops (crowd_editor.h).
#include "gui/crowd_editor.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "base/clock.h"
#include "crowd/polygon.h"

namespace troupe::gui {

using crowd::CageDomain;
using crowd::HandleSpec;

crowd::CageDomain CrowdEditor::domain_at(Vec2 px) const {
  return show_time_tracks && time_view_.contains(px) ? CageDomain::time : CageDomain::space;
}

// ---- picking ----

bool CrowdEditor::pick_vertex(Vec2 px, CageDomain domain, int& cage, int& vertex) const {
  double best = opt_.pick_radius_px;
  bool found = false;
  const View2D& v = view_of(domain);
  for (std::size_t c = 0; c < scene().cages.size(); ++c) {
    const auto& shape = scene().cages[c];
    if (shape.domain != domain) continue;
    for (std::size_t k = 0; k < shape.boundary.size(); ++k) {
      const double d = norm(v.to_screen(shape.boundary[k]) - px);
      if (d <= best) best = d, cage = static_cast<int>(c), vertex = static_cast<int>(k), found = true;
    }
  }
  return found;
}

bool CrowdEditor::pick_point(Vec2 px, int cage, long& id, int& index) const {
  if (cage < 0) return false;
  const auto& shape = scene().cages[static_cast<std::size_t>(cage)];
  if (shape.domain != CageDomain::space) return false;
  const double r = opt_.pick_radius_px / view_.pixels_per_metre;
  const Vec2 w = view_.to_world(px);
  double best = r;
  bool found = false;
  for (const auto& c : scene().characters)
    for (std::size_t k = 0; k < c.path.size(); ++k) {
      const double d = norm(c.path[k] - w);
      if (d <= best && crowd::point_in_polygon(shape.boundary, c.path[k]))
        best = d, id = c.id, index = static_cast<int>(k), found = true;
    }
  return found;
}

int CrowdEditor::cage_at(Vec2 world, CageDomain domain) const {
  for (int c = static_cast<int>(scene().cages.size()) - 1; c >= 0; --c) {
    const auto& shape = scene().cages[static_cast<std::size_t>(c)];
    if (shape.domain == domain && crowd::point_in_polygon(shape.boundary, world)) return c;
  }
  return -1;
}

// ---- input ----

void CrowdEditor::cancel_gesture() {
  if (gesture_ == Gesture::dragging && session_.drag_open()) apply(crowd::ReleaseOp{});
  gesture_ = Gesture::none;
  stroke_.clear();
}

void CrowdEditor::mouse_down(Vec2 px, int button, int mods) {
  last_px_ = px;
  if (gesture_ != Gesture::none) return;
  domain_ = domain_at(px);
  const View2D& v = view_of(domain_);
  if (show_3d && domain_ == CageDomain::space) {  // the 3D view only looks
    gesture_ = button == kLeft ? Gesture::orbit3d : Gesture::pan3d;
    return;
  }
  if (button == kRight || button == kMiddle) {
    gesture_ = Gesture::pan;
    return;
  }
  if (button != kLeft) return;
  const Vec2 w = v.to_world(px);
  if (tool_ == Tool::lasso || tool_ == Tool::cut) {
    gesture_ = Gesture::stroke;
    stroke_mods_ = mods;
    stroke_.assign(1, w);
    return;
  }
  int cage = -1, vertex = -1;
  const bool on_vertex = pick_vertex(px, domain_, cage, vertex);
  const int under = cage_at(w, domain_);
  if (tool_ == Tool::pin || (tool_ == Tool::select && (mods & kShift))) {
    HandleSpec at;
    long id = 0;
    int index = -1;
    if (on_vertex) {
      at.vertex = vertex;
      selected_ = cage;
      apply(crowd::PinOp{cage, at});
    } else if (domain_ == CageDomain::space && pick_point(px, under, id, index)) {
      at.character = id, at.index = index;
      selected_ = under;
      apply(crowd::PinOp{under, at});
    } else {
      fail(domain_ == CageDomain::space ? "pin: click a cage vertex or a path point inside a cage"
                                        : "pin: click a time cage's vertex");
    }
    return;
  }
  // Select tool: a vertex (or, on the ground, a path point inside the
  // selected cage) starts a drag once the mouse moves; elsewhere a click
  // selects the cage under it.
  drag_handle_ = HandleSpec{};
  if (on_vertex) {
    drag_cage_ = cage;
    drag_handle_.vertex = vertex;
    drag_offset_ = scene().cages[static_cast<std::size_t>(cage)].boundary[static_cast<std::size_t>(vertex)] - w;
    selected_ = cage;
    gesture_ = Gesture::pending_drag;
    return;
  }
  if (domain_ == CageDomain::time && under < 0 && !scene().characters.empty()) {
    // Off the time cages: drag the track under the mouse to another row.
    const int row = row_at(px);
    for (std::size_t c = 0; c < rows_.size(); ++c)
      if (rows_[c] == row) track_char_ = static_cast<int>(c);
    track_row_ = row;
    gesture_ = Gesture::track;
    return;
  }
  long id = 0;
  int index = -1;
  if (domain_ == CageDomain::space && under >= 0 && under == selected_ && pick_point(px, under, id, index)) {
    drag_cage_ = under;
    drag_handle_.character = id, drag_handle_.index = index;
    for (const auto& c : scene().characters)
      if (c.id == id) drag_offset_ = c.path[static_cast<std::size_t>(index)] - w;
    gesture_ = Gesture::pending_drag;
    return;
  }
  if (mods & kCtrl) {
    if (under >= 0 && under != selected_) second_ = under;
  } else {
    selected_ = under;
    second_ = -1;
  }
}

void CrowdEditor::mouse_move(Vec2 px) {
  const Vec2 delta = px - last_px_;
  last_px_ = px;
  const CageDomain d = gesture_ == Gesture::none ? domain_at(px) : domain_;
  const View2D& v = view_of(d);
  const Vec2 w = v.to_world(px);
  // A time drag moves along time only.
  const auto target = [&] { return d == CageDomain::space ? w + drag_offset_ : Vec2{w.x + drag_offset_.x, 0}; };
  switch (gesture_) {
    case Gesture::none: {
      int cage = -1, vertex = -1;
      if (pick_vertex(px, d, cage, vertex))
        hover_cage_ = cage, hover_vertex_ = vertex;
      else
        hover_cage_ = hover_vertex_ = -1;
      return;
    }
    case Gesture::pan:
      (d == CageDomain::space ? view_ : time_view_).pan_pixels(delta);
      return;
    case Gesture::orbit3d:
      camera.orbit(-0.01 * delta.x, 0.01 * delta.y);
      return;
    case Gesture::track:
      track_row_ = row_at(px);
      return;
    case Gesture::pan3d:
      camera.target = camera.target + camera.pan_delta(delta.x, delta.y, view_.size.y);
      return;
    case Gesture::stroke:
      if (norm(v.to_screen(stroke_.back()) - px) >= 3) stroke_.push_back(w);
      return;
    case Gesture::pending_drag: {
      HandleSpec h = drag_handle_;
      h.relative = false;
      h.value = target();
      const auto t0 = std::chrono::steady_clock::now();
      const bool opened = d == CageDomain::space ? apply(crowd::DragOp{drag_cage_, {h}, 1, false})
                                                 : apply(crowd::TimeDragOp{drag_cage_, {h}, 1, false});
      if (opened) {
        gesture_ = Gesture::dragging;
        move_ms_.push_back(base::ms_since(t0));
        solve_ms_.push_back(last_.solve_ms);
        multiply_ms_.push_back(last_.multiply_ms);
      } else {
        gesture_ = Gesture::none;
      }
      return;
    }
    case Gesture::dragging: {
      const auto t0 = std::chrono::steady_clock::now();
      if (apply(crowd::MoveOp{{target()}})) {
        move_ms_.push_back(base::ms_since(t0));
        solve_ms_.push_back(last_.solve_ms);
        multiply_ms_.push_back(last_.multiply_ms);
      }
      return;
    }
  }
}

void CrowdEditor::mouse_up(Vec2 px, int button) {
  last_px_ = px;
  switch (gesture_) {
    case Gesture::pan:
      if (button == kRight || button == kMiddle) gesture_ = Gesture::none;
      return;
    case Gesture::orbit3d:
    case Gesture::pan3d:
      gesture_ = Gesture::none;
      return;
    case Gesture::track: {
      gesture_ = Gesture::none;
      const int row = row_at(px);
      if (button == kLeft && track_char_ >= 0 && row != rows_[static_cast<std::size_t>(track_char_)])
        apply(crowd::MoveTrackOp{scene().characters[static_cast<std::size_t>(track_char_)].id, row});
      track_char_ = -1;
      return;
    }
    case Gesture::stroke:
      if (button != kLeft) return;
      stroke_.push_back(view_of(domain_).to_world(px));
      finish_stroke(stroke_mods_);
      gesture_ = Gesture::none;
      stroke_.clear();
      return;
    case Gesture::pending_drag:
      gesture_ = Gesture::none;  // a click on a vertex selects its cage
      return;
    case Gesture::dragging:
      if (button != kLeft) return;
      gesture_ = Gesture::none;
      apply(crowd::ReleaseOp{});
      return;
    case Gesture::none:
      return;
  }
}

void CrowdEditor::finish_stroke(int mods) {
  // Drop points that repeat (a click without motion makes no stroke).
  const View2D& v = view_of(domain_);
  std::vector<Vec2> pts;
  for (const Vec2& p : stroke_)
    if (pts.empty() || norm(v.to_screen(p) - v.to_screen(pts.back())) >= 1) pts.push_back(p);
  const auto domain_name = [](CageDomain d) { return d == CageDomain::space ? "space" : "time"; };
  const bool selected_here = selected_ >= 0 && scene().cages[static_cast<std::size_t>(selected_)].domain == domain_;
  if (tool_ == Tool::cut) {
    if (pts.size() < 2) return;
    const int cage = selected_here ? selected_ : cage_at(pts[pts.size() / 2], domain_);
    if (cage < 0) {
      fail(std::string("cut: select the ") + domain_name(domain_) + " cage to cut first (or draw across it)");
      return;
    }
    apply(crowd::CutOp{cage, pts});
    return;
  }
  if (pts.size() < 3) {
    fail("lasso: drag around the paths to enclose");
    return;
  }
  if (selected_ >= 0 && (mods & (kShift | kAlt))) {
    if (!selected_here) {
      fail(std::string(mods & kShift ? "append" : "crop") + ": the selected cage is a " +
           domain_name(scene().cages[static_cast<std::size_t>(selected_)].domain) + " cage; lasso in its panel");
      return;
    }
    if (mods & kShift)
      apply(crowd::AppendOp{selected_, pts, opt_.margin, opt_.max_vertices});
    else
      apply(crowd::CropOp{selected_, pts, opt_.margin, opt_.max_vertices});
    return;
  }
  crowd::MakeCageOp op;
  op.domain = domain_;
  op.lasso = pts;
  op.margin = opt_.margin;
  op.max_vertices = opt_.max_vertices;
  if (apply(op)) selected_ = static_cast<int>(scene().cages.size()) - 1, second_ = -1;
}

int CrowdEditor::row_at(Vec2 px) const {
  const int n = static_cast<int>(scene().characters.size());
  return std::clamp(static_cast<int>(std::lround(time_view_.to_world(px).y)), 0, std::max(0, n - 1));
}

void CrowdEditor::scroll(Vec2 px, double clicks) {
  if (show_3d && domain_at(px) == CageDomain::space) {
    camera.zoom(std::pow(1.15, clicks));
    return;
  }
  (domain_at(px) == CageDomain::space ? view_ : time_view_).zoom_at(px, std::pow(1.15, clicks));
}

}  // namespace troupe::gui
