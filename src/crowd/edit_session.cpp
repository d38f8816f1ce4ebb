#include "crowd/edit_session.h"
#include "base/clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "base/error.h"
#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/cage_convert.h"
#include "crowd/cage_ops.h"
#include "crowd/cage_transform.h"
#include "crowd/collision.h"
#include "crowd/collision_avoidance.h"
#include "crowd/generate.h"
#include "crowd/group_clip.h"
#include "crowd/polygon.h"
#include "crowd/selection.h"
#include "crowd/spatial_editor.h"
#include "crowd/stitch.h"
#include "crowd/temporal_editor.h"
#include "crowd/track_fit.h"
#include "crowd/track_order.h"

namespace troupe::crowd {
namespace {

using base::Clock;
using base::ms_since;

template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

struct Pin {
  int cage = 0;
  HandleSpec at;
  friend bool operator==(const Pin&, const Pin&) = default;
};

struct State {
  Scene scene;
  std::vector<Pin> pins;
};

int character_index(const Scene& s, long id) {
  for (std::size_t c = 0; c < s.characters.size(); ++c)
    if (s.characters[c].id == id) return static_cast<int>(c);
  throw base::Error("no character with id " + std::to_string(id));
}

PointRef point_of(const Scene& s, const HandleSpec& h) {
  const int c = character_index(s, h.character);
  if (h.index < 0 || h.index >= static_cast<int>(s.characters[c].path.size()))
    throw base::Error("character " + std::to_string(h.character) + " has no path point " + std::to_string(h.index) +
                      " (it has " + std::to_string(s.characters[c].path.size()) + ")");
  return {c, h.index};
}

void check_cage(const Scene& s, int cage, CageDomain want) {
  if (cage < 0 || cage >= static_cast<int>(s.cages.size()))
    throw base::Error("no cage " + std::to_string(cage) + " (the scene has " + std::to_string(s.cages.size()) + ")");
  if (s.cages[cage].domain != want)
    throw base::Error("cage " + std::to_string(cage) + " is a " +
                      (s.cages[cage].domain == CageDomain::space ? "space" : "time") + " cage, expected a " +
                      (want == CageDomain::space ? "space" : "time") + " cage");
}

long long moved(const Scene& a, const Scene& b) {
  long long n = 0;
  for (std::size_t c = 0; c < a.characters.size() && c < b.characters.size(); ++c)
    for (std::size_t k = 0; k < a.characters[c].path.size() && k < b.characters[c].path.size(); ++k)
      n += !(a.characters[c].path[k] == b.characters[c].path[k]) || a.characters[c].time[k] != b.characters[c].time[k];
  return n;
}

// The cage's boundary as the mesh orders it (counter-clockwise).
CageShape ccw(const CageShape& c) {
  CageShape out = c;
  if (signed_area2(out.boundary) < 0) std::reverse(out.boundary.begin(), out.boundary.end());
  return out;
}

}  // namespace

struct EditSession::Impl {
  SessionOptions opt;
  std::vector<EditOp> history;
  std::vector<State> states;  // undo stack; states[cursor] is the current state
  std::size_t cursor = 0;
  GroupClip clipboard;  // "copy" fills it; not part of the undo stack

  // An open drag (DragOp / TimeDragOp with release = false).
  struct Open {
    bool space = true;
    int cage = 0;
    CageShape shape;
    CageMesh mesh;
    CageBinding binding;
    SpatialEditor spatial;
    TemporalEditor temporal;
    Scene before;               // the scene before the drag
    std::vector<Vec2> disp;     // #E
    std::vector<Vec2> targets;  // the handles' current targets (the dragged ones first, then the pins)
    std::size_t dragged = 0;    // how many of them the user drags
    // Mouse moves write the enclosed points straight into the open drag's
    // scene in the path update's pass (space cages): where they live there.
    std::vector<Vec2*> slots;
    const Scene* slots_of = nullptr;
    bool write_through = false;
  };
  std::unique_ptr<Open> open;  // heap: the editors keep pointers into it

  const State& cur() const { return states[cursor]; }

  void push(State s) {
    states.resize(cursor + 1);
    states.push_back(std::move(s));
    ++cursor;
    std::size_t limit = static_cast<std::size_t>(std::max(1, opt.history_limit)) + 1;
    // And no more states than fit the memory budget (the current one and
    // one to undo to at least).
    const double each = static_cast<double>(scene_bytes(states.back().scene));
    if (each > 0) limit = std::min(limit, std::max<std::size_t>(2, static_cast<std::size_t>(opt.history_bytes / each)));
    if (states.size() > limit) {
      states.erase(states.begin(), states.begin() + static_cast<std::ptrdiff_t>(states.size() - limit));
      cursor = states.size() - 1;
    }
  }

  // What a copy of the scene holds, bytes (paths, time tracks, interactions; the rest is small).
  static std::size_t scene_bytes(const Scene& s) {
    return static_cast<std::size_t>(s.path_points()) * (sizeof(Vec2) + sizeof(double)) +
           s.spatial.size() * sizeof(SpatialInteraction) + s.temporal.size() * sizeof(TemporalInteraction) +
           s.characters.size() * sizeof(Character);
  }

  std::vector<Pin> pins_of(const std::vector<Pin>& pins, int cage) const {
    std::vector<Pin> out;
    for (const Pin& p : pins)
      if (p.cage == cage) out.push_back(p);
    return out;
  }

  // Pins after cage `cage` disappears (or is replaced): drop its pins,
  // shift later cages' by `shift`.
  static std::vector<Pin> drop_pins(const std::vector<Pin>& pins, int cage, int shift) {
    std::vector<Pin> out;
    for (Pin p : pins) {
      if (p.cage == cage) continue;
      if (p.cage > cage) p.cage += shift;
      out.push_back(p);
    }
    return out;
  }

  void deform(Open& o, const std::vector<Vec2>& boundary) {
    const CageDeformJob job{&o.binding, boundary, o.disp, opt.threads,
                            o.write_through ? std::span<Vec2* const>(o.slots) : std::span<Vec2* const>()};
    if (!job.Run())
      throw base::Error("cage deform: a boundary vertex is not finite, or the sizes do not match the cage");
  }

  // Starts a drag on `work`; fills report.
  void begin_drag(const Scene& work, const std::vector<Pin>& pins, int cage, const std::vector<HandleSpec>& specs,
                  bool space, std::vector<Vec2>& start2, std::vector<Vec2>& target2, Open& o) {
    check_cage(work, cage, space ? CageDomain::space : CageDomain::time);
    o.space = space;
    o.cage = cage;
    o.shape = ccw(work.cages[cage]);
    o.mesh = triangulate_cage(o.shape.boundary);
    o.binding = bind_cage(work, o.shape, {opt.padding});
    o.disp.assign(o.binding.points.size(), Vec2{});
    o.before = work;
    std::vector<HandleSpec> all = specs;
    for (const Pin& p : pins_of(pins, cage)) all.push_back(p.at);  // pins: where they are now
    const int m = o.mesh.boundary_count;
    std::vector<SpatialHandle> sh;
    std::vector<TemporalHandle> th;
    for (std::size_t h = 0; h < all.size(); ++h) {
      const HandleSpec& s = all[h];
      const bool pin = h >= specs.size();
      Vec2 at;
      if (s.is_vertex()) {
        if (s.vertex >= m)
          throw base::Error("cage " + std::to_string(cage) + " has " + std::to_string(m) + " vertices, no vertex " +
                            std::to_string(s.vertex));
        at = o.mesh.vertices[s.vertex];
      } else {
        const PointRef p = point_of(work, s);
        if (o.binding.row(p) < 0)
          throw base::Error("path point (" + std::to_string(s.character) + ", " + std::to_string(s.index) +
                            ") is not inside cage " + std::to_string(cage));
        at = space ? work.characters[p.character].path[p.index] : Vec2{work.characters[p.character].time[p.index], 0};
      }
      Vec2 to = pin ? at : (s.relative ? at + s.value : s.value);
      if (!space) to.y = 0;
      start2.push_back(space ? at : Vec2{at.x, 0});
      target2.push_back(to);
      if (space) {
        SpatialHandle x;
        x.kind = s.is_vertex() ? SpatialHandle::Kind::cage_vertex : SpatialHandle::Kind::path_point;
        x.vertex = s.vertex;
        if (!s.is_vertex()) x.point = point_of(work, s);
        x.target = at;
        x.pinned = pin;
        sh.push_back(x);
      } else {
        TemporalHandle x;
        x.kind = s.is_vertex() ? TemporalHandle::Kind::cage_vertex : TemporalHandle::Kind::track_point;
        x.vertex = s.vertex;
        if (!s.is_vertex()) x.point = point_of(work, s);
        x.target = at.x;
        th.push_back(x);
      }
    }
    if (space) {
      // The session measures eq. 4.1 on the scene it writes
      // (max_spatial_residual), cheaper than the solver's pass over E_M.
      SpatialOptions so;
      so.measure_interactions = false;
      so.snapback_algorithm = opt.snapback;
      o.spatial.begin(work, o.mesh, o.binding, sh, so);
    } else {
      o.temporal.begin(work, o.mesh, o.binding, th);
    }
  }

  // `steps` mouse moves from start to target.
  void move(Open& o, const std::vector<Vec2>& start, const std::vector<Vec2>& target, int steps, OpReport& r) {
    double solve = 0, mult = 0;
    for (int k = 1; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      std::vector<Vec2> t(start.size());
      for (std::size_t h = 0; h < start.size(); ++h) t[h] = start[h] + f * (target[h] - start[h]);
      auto t0 = Clock::now();
      if (o.space) {
        const auto st = o.spatial.solve(t);
        r.interactions = st.interactions;
        r.handle_residual = st.handle_residual_m;
      } else {
        std::vector<double> tt(t.size());
        for (std::size_t h = 0; h < t.size(); ++h) tt[h] = t[h].x;
        const auto st = o.temporal.solve(tt);
        r.interactions = st.interactions;
        r.handle_residual = st.handle_residual_s;
        r.sync_residual_s = st.sync_residual_s;
      }
      solve += ms_since(t0);
      t0 = Clock::now();
      if (o.space) deform(o, o.spatial.deformed_boundary());
      mult += ms_since(t0);
    }
    r.solve_ms = solve / steps;
    r.multiply_ms = o.space ? mult / steps : 0;
    r.enclosed_points = o.binding.enclosed();
    r.cage_vertices = o.mesh.boundary_count;
  }

  // One mouse move of the open drag: solve and update the open drag's
  // state in place (only the enclosed points and the cage change, so no
  // copy of the scene). Nothing changes if it throws.
  void move_open(const MoveOp& m, OpReport& r) {
    if (!open) throw base::Error("move: no drag is open (a drag or time_drag with \"release\": false opens one)");
    Open& o = *open;
    if (m.to.size() != o.dragged)
      throw base::Error("move: the open drag has " + std::to_string(o.dragged) + " dragged handle" +
                        (o.dragged == 1 ? "" : "s") + ", got " + std::to_string(m.to.size()) + " target" +
                        (m.to.size() == 1 ? "" : "s"));
    for (const Vec2& p : m.to)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw base::Error("move: a target is not finite");
    r.time = !o.space;
    std::vector<Vec2> targets = o.targets;
    for (std::size_t h = 0; h < m.to.size(); ++h) targets[h] = o.space ? m.to[h] : Vec2{m.to[h].x, 0};
    Scene& work = states[cursor].scene;
    if (o.space) {
      // The path update writes the points itself (after checking the
      // deformed cage is finite, so a failure writes nothing).
      if (o.slots_of != &work || o.slots.size() != o.binding.points.size()) {
        o.slots = cage_point_slots(o.binding, work);
        o.slots_of = &work;
      }
      o.write_through = true;
      try {
        move(o, targets, targets, 1, r);
      } catch (...) {
        o.write_through = false;
        throw;
      }
      o.write_through = false;
      work.cages[o.cage].boundary = o.spatial.deformed_boundary();
    } else {
      move(o, targets, targets, 1, r);
      write_deformation(o, work);  // checks every point before it writes any
    }
    o.targets = std::move(targets);
    if (o.space && opt.measure_moves) r.interaction_residual_m = max_spatial_residual(work);
    r.note = "drag open: release to finish";
  }

  // Writes the drag's current deformation into `work` (from o.before).
  void write(Open& o, Scene& work) {
    work = o.before;
    write_deformation(o, work);
    validate(work);
  }

  // The enclosed points and the cage boundary of the drag's current
  // deformation, written into `work` (the rest of it is left alone).
  void write_deformation(Open& o, Scene& work) {
    if (o.space) {
      apply_cage_displacements(o.binding, o.disp, work);
      work.cages[o.cage].boundary = o.spatial.deformed_boundary();
    } else {
      apply_cage_displacements(o.binding, o.temporal.displacements(), work);
      work.cages[o.cage].boundary = o.temporal.deformed_boundary();
    }
  }

  // paste / duplicate_with_variation: the clipboard into `work`, and a
  // space cage around what came in.
  void paste(Scene& work, const GroupClip& clip, const GroupTransform& t, const GroupVariation& v, bool make_cage,
             long first_id, OpReport& r) {
    if (work.path_points() + clip.path_points() > kMaxScenePoints)
      throw base::Error("paste: the scene would have " + std::to_string(work.path_points() + clip.path_points()) +
                        " path points, more than " + std::to_string(kMaxScenePoints));
    const std::vector<int> added = paste_group(work, clip, t, v, first_id);
    std::vector<PointRef> pts;
    for (int c : added)
      for (int k = 0; k < static_cast<int>(work.characters[static_cast<std::size_t>(c)].path.size()); ++k)
        pts.push_back({c, k});
    if (make_cage) work.cages.push_back(cage_around(work, pts, CageDomain::space, HullOptions{}));
    r.characters_added = static_cast<int>(added.size());
    r.clipboard_characters = static_cast<int>(clip.characters.size());
    r.moved_points = static_cast<long long>(pts.size());
    r.interaction_residual_m = max_spatial_residual(work);
  }

  void release(Open& o, Scene& work, OpReport& r) {
    const auto t0 = Clock::now();
    if (o.space) {
      const SnapbackStats st = o.spatial.release();
      r.snapback = st.needed;
      r.violated_edges = st.violated_edges;
      r.min_ratio = st.min_ratio_after, r.max_ratio = st.max_ratio_after;
      if (st.needed) {
        r.snapback_algorithm = snapback_algorithm_name(st.algorithm);
        r.snapback_objective = st.objective;
        r.snapback_lower_bound = st.lower_bound;
      }
      deform(o, o.spatial.deformed_boundary());
    } else {
      const TemporalSnapbackStats st = o.temporal.release();
      r.snapback = st.needed;
      r.violated_edges = st.active_before;
      r.min_ratio = st.after.min_ratio, r.max_ratio = st.after.max_ratio;
      r.sync_residual_s = st.after.sync_residual_s;
      r.handle_residual = st.after.handle_residual_s;
    }
    r.snapback_ms = ms_since(t0);
    write(o, work);
    if (o.space) r.interaction_residual_m = max_spatial_residual(work);
  }
};

EditSession::EditSession(Scene scene, SessionOptions options) : impl_(std::make_unique<Impl>()) {
  validate(scene);
  impl_->opt = options;
  impl_->states.push_back({std::move(scene), {}});
}
EditSession::~EditSession() = default;
EditSession::EditSession(EditSession&&) noexcept = default;
EditSession& EditSession::operator=(EditSession&&) noexcept = default;

const Scene& EditSession::scene() const { return impl_->cur().scene; }
const std::vector<EditOp>& EditSession::history() const { return impl_->history; }
bool EditSession::can_undo() const { return impl_->cursor > 0 || impl_->open != nullptr; }
bool EditSession::can_redo() const { return impl_->cursor + 1 < impl_->states.size(); }
bool EditSession::drag_open() const { return impl_->open != nullptr; }
const GroupClip& EditSession::clipboard() const { return impl_->clipboard; }
std::vector<std::pair<int, HandleSpec>> EditSession::pins() const {
  std::vector<std::pair<int, HandleSpec>> out;
  for (const Pin& p : impl_->cur().pins) out.emplace_back(p.cage, p.at);
  return out;
}

OpReport EditSession::apply(const EditOp& op) {
  Impl& d = *impl_;
  const auto t0 = Clock::now();
  OpReport r;
  r.op = op_name(op);
  if (const auto* m = std::get_if<MoveOp>(&op)) {
    d.move_open(*m, r);
    d.history.push_back(op);
    r.cages = static_cast<int>(scene().cages.size());
    r.ms = ms_since(t0);
    return r;
  }
  const bool is_release = std::holds_alternative<ReleaseOp>(op), is_undo = std::holds_alternative<UndoOp>(op);
  if (d.open && !is_release && !is_undo)
    throw base::Error(r.op + ": a drag is open on cage " + std::to_string(d.open->cage) +
                      " (release or undo it first)");
  if (const auto* c = std::get_if<CopyOp>(&op)) {
    // Reads the scene and fills the clipboard: no copy of the scene, no
    // new state (a copy is not undone).
    const Scene& now = d.cur().scene;
    std::vector<int> chosen;
    for (long id : c->characters) chosen.push_back(character_index(now, id));
    GroupClip clip = c->characters.empty() ? copy_group(now, c->cage) : copy_characters(now, chosen);
    r.clipboard_characters = static_cast<int>(clip.characters.size());
    d.clipboard = std::move(clip);
    d.history.push_back(op);
    r.cages = static_cast<int>(now.cages.size());
    r.ms = ms_since(t0);
    return r;
  }

  State next = d.cur();  // the op works on a copy: the scene is unchanged if it throws
  Scene& work = next.scene;
  bool new_state = true;
  bool replace_state = false;  // release: the open drag's state becomes final
  std::unique_ptr<Impl::Open> opened;
  const auto drag = [&](int cage, const std::vector<HandleSpec>& handles, int steps, bool release, bool space) {
    r.time = !space;
    auto od = std::make_unique<Impl::Open>();
    std::vector<Vec2> start, target;
    d.begin_drag(work, next.pins, cage, handles, space, start, target, *od);
    d.move(*od, start, target, steps, r);
    od->targets = target;
    od->dragged = handles.size();
    if (release) {
      d.release(*od, work, r);
    } else {
      d.write(*od, work);
      if (space) r.interaction_residual_m = max_spatial_residual(work);
      r.note = "drag open: release to finish";
      opened = std::move(od);
    }
  };

  std::visit(
      Overload{[&](const MakeCageOp& o) {
                 const HullOptions hull{o.margin, o.max_vertices};
                 CageShape c;
                 if (!o.lasso.empty()) {
                   c = make_cage(work, o.lasso, o.domain, hull);
                 } else {
                   std::vector<PointRef> pts;
                   for (long id : o.characters) {
                     const int ci = character_index(work, id);
                     const Character& ch = work.characters[ci];
                     for (int k = 0; k < static_cast<int>(ch.path.size()); ++k) {
                       // The scene frame the point is at, by its time track.
                       const double f = ch.time[static_cast<std::size_t>(k)] * work.fps;
                       if ((o.frame_from < 0 || f >= o.frame_from - 1e-6) && (o.frame_to < 0 || f <= o.frame_to + 1e-6))
                         pts.push_back({ci, k});
                     }
                   }
                   if (pts.empty()) throw base::Error("make_cage: the characters have no path point in the frames");
                   c = cage_around(work, pts, o.domain, hull);
                 }
                 work.cages.push_back(std::move(c));
               },
               [&](const DeleteCageOp& o) {
                 delete_cage(work, o.cage);
                 next.pins = Impl::drop_pins(next.pins, o.cage, -1);
               },
               [&](const DragOp& o) { drag(o.cage, o.handles, o.steps, o.release, true); },
               [&](const TimeDragOp& o) { drag(o.cage, o.handles, o.steps, o.release, false); },
               [&](const PinOp& o) {
                 if (o.cage < 0 || o.cage >= static_cast<int>(work.cages.size()))
                   throw base::Error("pin: no cage " + std::to_string(o.cage));
                 if (o.at.is_vertex()) {
                   if (o.at.vertex >= static_cast<int>(work.cages[o.cage].boundary.size()))
                     throw base::Error("pin: cage " + std::to_string(o.cage) + " has no vertex " +
                                       std::to_string(o.at.vertex));
                 } else {
                   const PointRef p = point_of(work, o.at);
                   const CageBinding b = bind_cage(work, ccw(work.cages[o.cage]), {d.opt.padding});
                   if (b.row(p) < 0)
                     throw base::Error("pin: the path point is not inside cage " + std::to_string(o.cage));
                 }
                 const Pin p{o.cage, o.at};
                 if (std::find(next.pins.begin(), next.pins.end(), p) == next.pins.end()) next.pins.push_back(p);
               },
               [&](const UnpinOp& o) {
                 if (o.cage < 0 || o.cage >= static_cast<int>(work.cages.size()))
                   throw base::Error("unpin: no cage " + std::to_string(o.cage));
                 next.pins = Impl::drop_pins(next.pins, o.cage, 0);
               },
               [&](const MoveOp&) {},  // handled before the copy above
               [&](const ReleaseOp&) {
                 if (!d.open) throw base::Error("release: no drag is open");
                 d.release(*d.open, work, r);
                 replace_state = true;
               },
               [&](const CutOp& o) {
                 cut_cage(work, o.cage, o.polyline);
                 next.pins = Impl::drop_pins(next.pins, o.cage, +1);
               },
               [&](const MergeOp& o) {
                 const int keep = merge_cages(work, o.a, o.b, {o.margin, o.max_vertices});
                 const int gone = std::max(o.a, o.b);
                 next.pins = Impl::drop_pins(Impl::drop_pins(next.pins, keep, 0), gone, -1);
               },
               [&](const AppendOp& o) {
                 append_to_cage(work, o.cage, o.lasso, {o.margin, o.max_vertices});
                 next.pins = Impl::drop_pins(next.pins, o.cage, 0);
               },
               [&](const CropOp& o) {
                 crop_cage(work, o.cage, o.lasso, {o.margin, o.max_vertices});
                 next.pins = Impl::drop_pins(next.pins, o.cage, 0);
               },
               [&](const ConvertOp& o) {
                 if (o.cage < 0 || o.cage >= static_cast<int>(work.cages.size()))
                   throw base::Error("convert: no cage " + std::to_string(o.cage));
                 work.cages[o.cage] = convert_cage(work, work.cages[o.cage], o.to, {o.margin, o.max_vertices});
                 next.pins = Impl::drop_pins(next.pins, o.cage, 0);
               },
               [&](const SortTracksOp& o) { sort_tracks(work, o.by, o.axis); },
               [&](const MoveTrackOp& o) {
                 const int c = character_index(work, o.character);
                 const int n = static_cast<int>(work.characters.size());
                 if (o.row >= n)
                   throw base::Error("move_track: row " + std::to_string(o.row) + " is past the last track (" +
                                     std::to_string(n - 1) + ")");
                 std::vector<int> order = work.track_order;
                 if (order.empty())
                   for (int k = 0; k < n; ++k) order.push_back(k);
                 order.erase(std::find(order.begin(), order.end(), c));
                 order.insert(order.begin() + o.row, c);
                 work.track_order = std::move(order);
               },
               [&](const ResolveCollisionsOp& o) {
                 CollisionOptions co;
                 co.radius = o.radius;
                 const CollisionStats st = resolve_collisions(work, co);
                 r.collisions_before = st.collisions_before;
                 r.collisions_after = st.collisions_after;
                 r.mean_deviation_m = st.mean_deviation_m;
                 r.interaction_residual_m = max_spatial_residual(work);
                 r.partner_distance_change_m = max_partner_distance_change(d.cur().scene, work);
                 if (!st.converged) r.note = "stopped at the iteration cap with collisions left";
               },
               [&](const CopyOp&) {},  // handled before the copy above
               [&](const PasteOp& o) { d.paste(work, d.clipboard, o.transform, {}, o.cage, o.first_id, r); },
               [&](const DuplicateWithVariationOp& o) {
                 d.paste(work, d.clipboard, o.transform, o.variation, o.cage, o.first_id, r);
               },
               [&](const GenerateOp& o) {
                 GenerateOptions go;
                 go.fps = work.fps;
                 go.seed = o.seed;
                 Scene g = generate_scene(o.kind, go);
                 GroupClip clip{g.fps, std::move(g.characters), std::move(g.spatial), std::move(g.temporal)};
                 d.paste(work, clip, o.transform, {}, o.cage, o.first_id, r);
                 const GroupTransform t = resolve_pivots(o.transform, clip.centroid(), clip.first_time());
                 for (Obstacle& ob : g.obstacles) {
                   for (Vec2& v : ob.polygon) v = transform_point(t, v);
                   work.obstacles.push_back(std::move(ob));
                 }
               },
               [&](const AddObstacleOp& o) { work.obstacles.push_back({o.polygon}); },
               [&](const UntieOp& o) { r.interactions_removed = untie_cage(work, o.cage); },
               [&](const FitOp& o) {
                 check_cage(work, o.cage, CageDomain::space);
                 // Vertices along the long sides first (at most 1/100 of the
                 // perimeter apart, and 1 m), so the boundary can bend.
                 std::vector<Vec2>& boundary = work.cages[static_cast<std::size_t>(o.cage)].boundary;
                 double perimeter = 0;
                 for (std::size_t v = 0; v < boundary.size(); ++v)
                   perimeter += norm(boundary[(v + 1) % boundary.size()] - boundary[v]);
                 boundary = subdivide_polygon(boundary, std::max(1.0, perimeter / 100));
                 if (boundary.size() > static_cast<std::size_t>(kMaxCageVertices))
                   throw base::Error("fit: cage " + std::to_string(o.cage) + " would have " +
                                     std::to_string(boundary.size()) + " vertices, more than " +
                                     std::to_string(kMaxCageVertices));
                 const std::vector<Vec2> to = carry_along_curve(
                     ccw(work.cages[static_cast<std::size_t>(o.cage)]).boundary, o.axis[0], o.axis[1], o.curve);
                 std::vector<HandleSpec> handles;
                 for (std::size_t v = 0; v < to.size(); ++v) {
                   HandleSpec h;
                   h.vertex = static_cast<int>(v);
                   h.value = to[v];
                   handles.push_back(h);
                 }
                 // The cage's vertices are new: its pins (by vertex number) no longer mean where they were.
                 next.pins = Impl::drop_pins(next.pins, o.cage, 0);
                 drag(o.cage, handles, o.steps, true, true);
               },
               [&](const SlowRegionOp& o) {
                 r.slowed_characters = slow_down_in_region(work, o.polygon, o.speed_factor, o.ramp);
                 work.regions.push_back({o.polygon, o.speed_factor, o.ramp, o.gait});
               },
               [&](const TransformOp& o) {
                 r.moved_points = transform_cage(work, o.cage, o.transform, {d.opt.padding});
                 r.interaction_residual_m = max_spatial_residual(work);
               },
               [&](const StitchOp& o) {
                 StitchOptions so;
                 so.gap = o.gap;
                 so.bind.padding = d.opt.padding;
                 so.snapback = d.opt.snapback;
                 const std::size_t before = work.characters.size();
                 const StitchReport st = stitch_groups(work, o.from, o.to, so);
                 r.stitched_pairs = st.pairs;
                 r.characters_removed = static_cast<int>(before - work.characters.size());
                 r.handle_residual = st.handle_residual_m;
                 r.transition_max_speed_m_s = st.max_speed_m_s;
                 r.interaction_residual_m = max_spatial_residual(work);
                 // Pins on the moved cage, and pins on joined characters, go.
                 std::vector<Pin> kept;
                 for (const Pin& p : Impl::drop_pins(next.pins, o.to, 0)) {
                   bool alive = p.at.is_vertex();
                   for (const Character& c : work.characters)
                     alive = alive || (c.id == p.at.character && p.at.index < static_cast<int>(c.path.size()));
                   if (alive) kept.push_back(p);
                 }
                 next.pins = std::move(kept);
                 if (st.unpaired_ends || st.unpaired_starts)
                   r.note = std::to_string(st.unpaired_ends) + " end(s) and " + std::to_string(st.unpaired_starts) +
                            " start(s) had no partner";
               },
               [&](const UndoOp&) {
                 new_state = false;
                 if (d.open) {  // cancel the open drag: drop the state that showed it
                   d.open.reset();
                   d.states.resize(d.cursor);
                   --d.cursor;
                   return;
                 }
                 if (d.cursor == 0) throw base::Error("undo: nothing to undo");
                 --d.cursor;
               },
               [&](const RedoOp&) {
                 new_state = false;
                 if (d.cursor + 1 >= d.states.size()) throw base::Error("redo: nothing to redo");
                 ++d.cursor;
               }},
      op);

  if (new_state) {
    validate(work);
    if (replace_state) {
      r.moved_points = moved(d.open->before, work);
      d.states[d.cursor] = std::move(next);
      d.open.reset();
    } else {
      if (r.moved_points == 0) r.moved_points = moved(d.cur().scene, work);
      d.push(std::move(next));
      d.open = std::move(opened);
    }
  }
  d.history.push_back(op);
  r.cages = static_cast<int>(scene().cages.size());
  r.ms = ms_since(t0);
  return r;
}

}  // namespace troupe::crowd
