#include "crowd/edit_ops.h"

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_read.h"

namespace troupe::crowd {

using json = nlohmann::json;

namespace {

constexpr const char* kFormat = "troupe-ops";
constexpr int kVersion = 1;

template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

class Reader {
 public:
  Reader(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  std::vector<ScriptOp> read() {
    const json doc = base::parse_json_strict(text_, name_);
    const json* ops = &doc;
    std::string base;
    if (doc.is_object()) {
      known(doc, "", {"format", "version", "ops"});
      const json& f = req(doc, "format", "");
      if (!f.is_string() || f.get<std::string>() != kFormat)
        fail("format", std::string("expected \"") + kFormat + "\"");
      const int v = whole(req(doc, "version", ""), "version");
      if (v != kVersion) fail("version", "version " + std::to_string(v) + " is not one this troupe reads (1)");
      ops = &req(doc, "ops", "");
      base = "ops";
    }
    if (!ops->is_array()) fail(base, "expected an array of ops");
    std::vector<ScriptOp> out;
    for (std::size_t n = 0; n < ops->size(); ++n) {
      const std::string w = base + "[" + std::to_string(n) + "]";
      out.push_back({op((*ops)[n], w), base::json_line_of(text_, w)});
    }
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw base::ParseError(name_, base::json_line_of(text_, where), where.empty() ? what : where + ": " + what);
  }
  static std::string dot(const std::string& w, const char* k) { return w.empty() ? k : w + "." + k; }
  const json& req(const json& o, const char* key, const std::string& w) const {
    const auto it = o.find(key);
    if (it == o.end()) fail(w, std::string("missing required key \"") + key + "\"");
    return *it;
  }
  void known(const json& o, const std::string& w, std::initializer_list<const char*> keys) const {
    for (const auto& [k, v] : o.items()) {
      bool ok = false;
      for (const char* key : keys) ok = ok || k == key;
      if (!ok) {
        std::string list;
        for (const char* key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
        fail(w, "unknown key \"" + k + "\" (expected " + list + ")");
      }
    }
  }
  double number(const json& j, const std::string& w) const {
    if (!j.is_number() || !std::isfinite(j.get<double>())) fail(w, "expected a finite number");
    return j.get<double>();
  }
  int whole(const json& j, const std::string& w) const {
    if (!j.is_number_integer()) fail(w, "expected a whole number");
    const auto v = j.get<long long>();
    if (v < -2147483647LL || v > 2147483647LL ||
        (j.is_number_unsigned() && j.get<unsigned long long>() > 2147483647ULL))
      fail(w, "expected a whole number from -2147483647 to 2147483647");
    return static_cast<int>(v);
  }
  long id(const json& j, const std::string& w) const {
    if (!j.is_number_integer() ||
        (j.is_number_unsigned() && j.get<unsigned long long>() > 9'000'000'000'000'000'000ULL))
      fail(w, "expected a character id (a whole number)");
    return j.get<long>();
  }
  Vec2 point(const json& j, const std::string& w) const {
    if (!j.is_array() || j.size() != 2) fail(w, "expected [x, y]");
    return {number(j[0], w + "[0]"), number(j[1], w + "[1]")};
  }
  std::vector<Vec2> points(const json& j, const std::string& w) const {
    if (!j.is_array()) fail(w, "expected an array of [x, y] points");
    std::vector<Vec2> p;
    for (std::size_t k = 0; k < j.size(); ++k) p.push_back(point(j[k], w + "[" + std::to_string(k) + "]"));
    return p;
  }
  // A lasso: a polygon, so at least 3 points (fewer enclose nothing).
  std::vector<Vec2> lasso(const json& j, const std::string& w) const {
    std::vector<Vec2> p = points(j, w);
    if (p.size() < 3) fail(w, "expected a lasso of at least 3 [x, y] points, got " + std::to_string(p.size()));
    return p;
  }
  int frame(const json& j, const std::string& w) const {
    if (!j.is_number_integer()) fail(w, "expected a scene frame (a whole number)");
    const long long v = j.get<long long>();
    if (v < -kMaxScriptFrame || v > kMaxScriptFrame)
      fail(w, "expected a scene frame within ±" + std::to_string(kMaxScriptFrame) + ", got " + j.dump());
    return static_cast<int>(v);
  }
  CageDomain domain(const json& j, const std::string& w) const {
    if (j == "space") return CageDomain::space;
    if (j == "time") return CageDomain::time;
    fail(w, "expected \"space\" or \"time\"");
  }
  int between(const json& o, const char* key, const std::string& w, int def, int lo, int hi) const {
    const auto it = o.find(key);
    if (it == o.end()) return def;
    if (!it->is_number_integer())
      fail(dot(w, key), "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
    const long long v = it->get<long long>();
    if (v < lo || v > hi)
      fail(dot(w, key), "must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + it->dump());
    return static_cast<int>(v);
  }
  // A number in (0, hi]; `unit` names what it measures in the messages.
  double positive(const json& o, const char* key, const std::string& w, double def, double hi, const char* unit) const {
    const auto it = o.find(key);
    if (it == o.end()) return def;
    const double v = number(*it, dot(w, key));
    if (!(v > 0) || v > hi)
      fail(dot(w, key), std::string("must be positive and at most ") + text(hi) + " " + unit + ", got " + text(v));
    return v;
  }
  static std::string text(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  }
  bool flag(const json& o, const char* key, const std::string& w, bool def) const {
    const auto it = o.find(key);
    if (it == o.end()) return def;
    if (!it->is_boolean()) fail(dot(w, key), "expected true or false");
    return it->get<bool>();
  }
  // {"vertex": k} or {"point": [id, index]}, with "to" or "by" when `move`.
  HandleSpec handle(const json& j, const std::string& w, bool move, bool time) const {
    if (!j.is_object()) fail(w, "expected a handle object");
    if (move)
      known(j, w, {"vertex", "point", "to", "by"});
    else
      known(j, w, {"vertex", "point"});
    HandleSpec h;
    const bool v = j.contains("vertex"), p = j.contains("point");
    if (v == p) fail(w, "expected exactly one of \"vertex\" or \"point\"");
    if (v) {
      h.vertex = whole(j["vertex"], dot(w, "vertex"));
      if (h.vertex < 0) fail(dot(w, "vertex"), "must be ≥ 0");
    } else {
      const json& pt = j["point"];
      if (!pt.is_array() || pt.size() != 2) fail(dot(w, "point"), "expected [character id, point index]");
      h.character = id(pt[0], dot(w, "point") + "[0]");
      h.index = whole(pt[1], dot(w, "point") + "[1]");
      if (h.index < 0) fail(dot(w, "point") + "[1]", "must be ≥ 0");
    }
    if (move) {
      const bool to = j.contains("to"), by = j.contains("by");
      if (to == by) fail(w, "expected exactly one of \"to\" or \"by\"");
      h.relative = by;
      const json& val = to ? j["to"] : j["by"];
      const std::string vw = dot(w, to ? "to" : "by");
      if (time && !(val.is_number() && std::isfinite(val.get<double>())))
        fail(vw, "expected a number of seconds (a time cage moves in time only)");
      h.value = time ? Vec2{number(val, vw), 0} : point(val, vw);
    }
    return h;
  }
  std::vector<HandleSpec> handles(const json& o, const std::string& w, bool time) const {
    const json& a = req(o, "handles", w);
    if (!a.is_array() || a.empty()) fail(dot(w, "handles"), "expected a non-empty array of handles");
    std::vector<HandleSpec> h;
    for (std::size_t k = 0; k < a.size(); ++k)
      h.push_back(handle(a[k], dot(w, "handles") + "[" + std::to_string(k) + "]", true, time));
    return h;
  }
  int cage(const json& o, const std::string& w, const char* key = "cage") const {
    const int c = whole(req(o, key, w), dot(w, key));
    if (c < 0) fail(dot(w, key), "must be ≥ 0");
    return c;
  }

  // The keys of a GroupTransform (offset, rotation_deg, scale, pivot,
  // time_offset, time_scale, time_pivot), all optional.
  GroupTransform transform(const json& j, const std::string& w) const {
    GroupTransform t;
    if (j.contains("offset")) t.offset = point(j["offset"], dot(w, "offset"));
    if (j.contains("rotation_deg")) {
      t.rotation_deg = number(j["rotation_deg"], dot(w, "rotation_deg"));
      if (std::abs(t.rotation_deg) > kMaxAngle) fail(dot(w, "rotation_deg"), "must be within ±" + text(kMaxAngle));
    }
    t.scale = scale(j, "scale", w);
    if (j.contains("pivot")) t.pivot = point(j["pivot"], dot(w, "pivot"));
    if (j.contains("time_offset")) t.time_offset = number(j["time_offset"], dot(w, "time_offset"));
    t.time_scale = scale(j, "time_scale", w);
    if (j.contains("time_pivot")) t.time_pivot = number(j["time_pivot"], dot(w, "time_pivot"));
    for (const double v : {t.offset.x, t.offset.y, t.time_offset, t.pivot.value_or(Vec2{}).x,
                           t.pivot.value_or(Vec2{}).y, t.time_pivot.value_or(0.0)})
      if (std::abs(v) > kMaxSceneExtent) fail(w, "an offset or pivot is beyond ±" + text(kMaxSceneExtent));
    return t;
  }
  double scale(const json& o, const char* key, const std::string& w) const {
    const auto it = o.find(key);
    if (it == o.end()) return 1;
    const double v = number(*it, dot(w, key));
    if (!(v >= 1 / kMaxScale && v <= kMaxScale))
      fail(dot(w, key), "must be from " + text(1 / kMaxScale) + " to " + text(kMaxScale) + ", got " + text(v));
    return v;
  }
  double nonnegative(const json& o, const char* key, const std::string& w, double hi, const char* unit,
                     double def = 0) const {
    const auto it = o.find(key);
    if (it == o.end()) return def;
    const double v = number(*it, dot(w, key));
    if (!(v >= 0) || v > hi)
      fail(dot(w, key), std::string("must be from 0 to ") + text(hi) + " " + unit + ", got " + text(v));
    return v;
  }

  EditOp op(const json& j, const std::string& w) const {
    if (!j.is_object()) fail(w, "expected an op object {\"op\": …}");
    const json& name = req(j, "op", w);
    if (!name.is_string()) fail(dot(w, "op"), "expected the op's name");
    const std::string n = name.get<std::string>();
    const std::string ww = w + " (" + n + ")";
    (void)ww;
    if (n == "make_cage") {
      known(j, w, {"op", "domain", "lasso", "characters", "frames", "margin", "max_vertices"});
      MakeCageOp o;
      if (j.contains("domain")) o.domain = domain(j["domain"], dot(w, "domain"));
      if (j.contains("lasso")) o.lasso = lasso(j["lasso"], dot(w, "lasso"));
      if (j.contains("characters")) {
        const json& c = j["characters"];
        if (!c.is_array()) fail(dot(w, "characters"), "expected an array of character ids");
        for (std::size_t k = 0; k < c.size(); ++k)
          o.characters.push_back(id(c[k], dot(w, "characters") + "[" + std::to_string(k) + "]"));
      }
      if (o.lasso.empty() == o.characters.empty()) fail(w, "expected exactly one of \"lasso\" or \"characters\"");
      if (j.contains("frames")) {
        const json& f = j["frames"];
        if (!f.is_array() || f.size() != 2) fail(dot(w, "frames"), "expected [first, last] scene frames");
        o.frame_from = frame(f[0], dot(w, "frames") + "[0]");
        o.frame_to = frame(f[1], dot(w, "frames") + "[1]");
      }
      o.margin = positive(j, "margin", w, o.margin, kMaxMargin, "(metres or seconds)");
      o.max_vertices = between(j, "max_vertices", w, o.max_vertices, 4, kMaxCageVertices);
      return o;
    }
    if (n == "delete_cage") {
      known(j, w, {"op", "cage"});
      return DeleteCageOp{cage(j, w)};
    }
    if (n == "drag" || n == "time_drag") {
      known(j, w, {"op", "cage", "handles", "steps", "release"});
      const bool time = n == "time_drag";
      const int c = cage(j, w);
      auto h = handles(j, w, time);
      const int steps = between(j, "steps", w, 10, 1, kMaxDragSteps);
      const bool rel = flag(j, "release", w, true);
      if (time) return TimeDragOp{c, std::move(h), steps, rel};
      return DragOp{c, std::move(h), steps, rel};
    }
    if (n == "pin") {
      known(j, w, {"op", "cage", "vertex", "point"});
      json hj = j;
      hj.erase("op");
      hj.erase("cage");
      return PinOp{cage(j, w), handle(hj, w, false, false)};
    }
    if (n == "unpin") {
      known(j, w, {"op", "cage"});
      return UnpinOp{cage(j, w)};
    }
    if (n == "move") {
      known(j, w, {"op", "to"});
      MoveOp o{points(req(j, "to", w), dot(w, "to"))};
      if (o.to.empty()) fail(dot(w, "to"), "expected the dragged handles' targets, one [x, y] each");
      return o;
    }
    if (n == "release") {
      known(j, w, {"op"});
      return ReleaseOp{};
    }
    if (n == "cut") {
      known(j, w, {"op", "cage", "polyline"});
      return CutOp{cage(j, w), points(req(j, "polyline", w), dot(w, "polyline"))};
    }
    if (n == "merge") {
      known(j, w, {"op", "cages", "margin", "max_vertices"});
      const json& c = req(j, "cages", w);
      if (!c.is_array() || c.size() != 2) fail(dot(w, "cages"), "expected [a, b]");
      MergeOp o{whole(c[0], dot(w, "cages") + "[0]"), whole(c[1], dot(w, "cages") + "[1]")};
      o.margin = positive(j, "margin", w, o.margin, kMaxMargin, "(metres or seconds)");
      o.max_vertices = between(j, "max_vertices", w, o.max_vertices, 4, kMaxCageVertices);
      return o;
    }
    if (n == "append" || n == "crop") {
      known(j, w, {"op", "cage", "lasso", "margin", "max_vertices"});
      const int c = cage(j, w);
      auto l = lasso(req(j, "lasso", w), dot(w, "lasso"));
      const double m = positive(j, "margin", w, 1.0, kMaxMargin, "(metres or seconds)");
      const int mv = between(j, "max_vertices", w, 40, 4, kMaxCageVertices);
      if (n == "append") return AppendOp{c, std::move(l), m, mv};
      return CropOp{c, std::move(l), m, mv};
    }
    if (n == "convert") {
      known(j, w, {"op", "cage", "to", "margin", "max_vertices"});
      ConvertOp o{cage(j, w), domain(req(j, "to", w), dot(w, "to"))};
      o.margin = positive(j, "margin", w, o.margin, kMaxMargin, "(metres or seconds)");
      o.max_vertices = between(j, "max_vertices", w, o.max_vertices, 4, kMaxCageVertices);
      return o;
    }
    if (n == "move_track") {
      known(j, w, {"op", "character", "row"});
      MoveTrackOp o;
      o.character = id(req(j, "character", w), dot(w, "character"));
      o.row = whole(req(j, "row", w), dot(w, "row"));
      if (o.row < 0) fail(dot(w, "row"), "must be ≥ 0");
      return o;
    }
    if (n == "sort_tracks") {
      known(j, w, {"op", "by", "axis"});
      SortTracksOp o;
      const json& b = req(j, "by", w);
      static const std::pair<const char*, TrackSort> keys[] = {
          {"index", TrackSort::index}, {"id", TrackSort::id},         {"x", TrackSort::x},    {"y", TrackSort::y},
          {"axis", TrackSort::axis},   {"timing", TrackSort::timing}, {"end", TrackSort::end}};
      bool found = false;
      for (const auto& [k, v] : keys)
        if (b == k) o.by = v, found = true;
      if (!found) fail(dot(w, "by"), "expected one of index, id, x, y, axis, timing, end");
      if (j.contains("axis")) o.axis = point(j["axis"], dot(w, "axis"));
      return o;
    }
    if (n == "resolve_collisions") {
      known(j, w, {"op", "radius"});
      return ResolveCollisionsOp{positive(j, "radius", w, 0.5, kMaxCollisionRadius, "m")};
    }
    if (n == "copy") {
      known(j, w, {"op", "cage", "characters"});
      CopyOp o;
      if (j.contains("characters") == j.contains("cage")) fail(w, "expected exactly one of \"cage\" or \"characters\"");
      if (j.contains("cage")) return CopyOp{cage(j, w), {}};
      const json& c = j["characters"];
      if (!c.is_array() || c.empty()) fail(dot(w, "characters"), "expected a non-empty array of character ids");
      for (std::size_t k = 0; k < c.size(); ++k)
        o.characters.push_back(id(c[k], dot(w, "characters") + "[" + std::to_string(k) + "]"));
      return o;
    }
    if (n == "paste" || n == "duplicate_with_variation") {
      const bool vary = n == "duplicate_with_variation";
      if (vary)
        known(j, w,
              {"op", "offset", "rotation_deg", "scale", "pivot", "time_offset", "time_scale", "time_pivot", "make_cage",
               "first_id", "jitter", "time_jitter", "vary_clip", "seed"});
      else
        known(j, w,
              {"op", "offset", "rotation_deg", "scale", "pivot", "time_offset", "time_scale", "time_pivot", "make_cage",
               "first_id"});
      const GroupTransform t = transform(j, w);
      const bool make = flag(j, "make_cage", w, true);
      const long first = j.contains("first_id") ? id(j["first_id"], dot(w, "first_id")) : 0;
      if (!vary) return PasteOp{t, make, first};
      GroupVariation v;
      v.position = nonnegative(j, "jitter", w, kMaxMargin, "m");
      v.time = nonnegative(j, "time_jitter", w, kMaxMargin, "s");
      v.clip = flag(j, "vary_clip", w, false);
      if (j.contains("seed")) {
        const json& sd = j["seed"];
        if (!sd.is_number_unsigned()) fail(dot(w, "seed"), "expected a whole number ≥ 0");
        v.seed = sd.get<std::uint64_t>();
      }
      return DuplicateWithVariationOp{t, v, make, first};
    }
    if (n == "transform") {
      known(j, w,
            {"op", "cage", "offset", "rotation_deg", "scale", "pivot", "time_offset", "time_scale", "time_pivot"});
      return TransformOp{cage(j, w), transform(j, w)};
    }
    if (n == "stitch") {
      known(j, w, {"op", "cages", "gap"});
      const json& c = req(j, "cages", w);
      if (!c.is_array() || c.size() != 2) fail(dot(w, "cages"), "expected [from, to]");
      StitchOp o{whole(c[0], dot(w, "cages") + "[0]"), whole(c[1], dot(w, "cages") + "[1]")};
      o.gap = positive(j, "gap", w, o.gap, kMaxMargin, "s");
      return o;
    }
    if (n == "generate") {
      known(j, w,
            {"op", "kind", "seed", "offset", "rotation_deg", "scale", "pivot", "time_offset", "time_scale",
             "time_pivot", "make_cage", "first_id"});
      GenerateOp o;
      const json& k = req(j, "kind", w);
      const auto kind = k.is_string() ? parse_generated_kind(k.get<std::string>()) : std::nullopt;
      if (!kind) fail(dot(w, "kind"), "expected one of " + generated_kind_names());
      o.kind = *kind;
      if (j.contains("seed")) {
        if (!j["seed"].is_number_unsigned()) fail(dot(w, "seed"), "expected a whole number ≥ 0");
        o.seed = j["seed"].get<std::uint64_t>();
      }
      o.transform = transform(j, w);
      o.cage = flag(j, "make_cage", w, true);
      if (j.contains("first_id")) o.first_id = id(j["first_id"], dot(w, "first_id"));
      return o;
    }
    if (n == "fit") {
      known(j, w, {"op", "cage", "axis", "curve", "steps"});
      FitOp o;
      o.cage = cage(j, w);
      const std::vector<Vec2> a = points(req(j, "axis", w), dot(w, "axis"));
      if (a.size() != 2) fail(dot(w, "axis"), "expected [[x, y], [x, y]]: where the straight line starts and ends");
      o.axis = {a[0], a[1]};
      o.curve = points(req(j, "curve", w), dot(w, "curve"));
      if (o.curve.size() < 2) fail(dot(w, "curve"), "expected at least 2 [x, y] points");
      o.steps = between(j, "steps", w, 10, 1, kMaxDragSteps);
      return o;
    }
    if (n == "slow_region") {
      known(j, w, {"op", "polygon", "speed_factor", "ramp", "gait"});
      SlowRegionOp o;
      o.polygon = points(req(j, "polygon", w), dot(w, "polygon"));
      if (o.polygon.size() < 3) fail(dot(w, "polygon"), "expected at least 3 [x, y] vertices");
      o.speed_factor = positive(j, "speed_factor", w, o.speed_factor, 1.0, "(a fraction of the speed)");
      o.ramp = nonnegative(j, "ramp", w, kMaxMargin, "m", o.ramp);
      if (j.contains("gait")) {
        if (!j["gait"].is_string()) fail(dot(w, "gait"), "expected a gait name such as \"walk\"");
        o.gait = j["gait"].get<std::string>();
      }
      return o;
    }
    if (n == "untie") {
      known(j, w, {"op", "cage"});
      return UntieOp{cage(j, w)};
    }
    if (n == "add_obstacle") {
      known(j, w, {"op", "polygon"});
      AddObstacleOp o{points(req(j, "polygon", w), dot(w, "polygon"))};
      if (o.polygon.size() < 3) fail(dot(w, "polygon"), "expected at least 3 [x, y] vertices");
      return o;
    }
    if (n == "undo") {
      known(j, w, {"op"});
      return UndoOp{};
    }
    if (n == "redo") {
      known(j, w, {"op"});
      return RedoOp{};
    }
    fail(dot(w, "op"), "unknown op \"" + n +
                           "\" (expected make_cage, delete_cage, drag, time_drag, pin, unpin, release, cut, merge, "
                           "append, crop, convert, sort_tracks, move_track, resolve_collisions, copy, paste, "
                           "duplicate_with_variation, transform, stitch, generate, add_obstacle, untie, fit, "
                           "slow_region, undo, redo)");
  }

  std::string_view text_;
  const std::string& name_;
};

void put(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";  // keep it a JSON number with a fraction
  out += s;
}
void put(std::string& out, Vec2 p) {
  out += '[';
  put(out, p.x);
  out += ", ";
  put(out, p.y);
  out += ']';
}
void put(std::string& out, const std::vector<Vec2>& pts) {
  out += '[';
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (k) out += ", ";
    put(out, pts[k]);
  }
  out += ']';
}
const char* domain_name(CageDomain d) { return d == CageDomain::space ? "space" : "time"; }
void put_handle(std::string& out, const HandleSpec& h, bool move, bool time) {
  out += '{';
  if (h.is_vertex())
    out += "\"vertex\": " + std::to_string(h.vertex);
  else
    out += "\"point\": [" + std::to_string(h.character) + ", " + std::to_string(h.index) + "]";
  if (move) {
    out += h.relative ? ", \"by\": " : ", \"to\": ";
    if (time)
      put(out, h.value.x);
    else
      put(out, h.value);
  }
  out += '}';
}
void put_handles(std::string& out, const std::vector<HandleSpec>& hs, bool time) {
  out += "\"handles\": [";
  for (std::size_t k = 0; k < hs.size(); ++k) {
    if (k) out += ", ";
    put_handle(out, hs[k], true, time);
  }
  out += ']';
}
void put_transform(std::string& out, const GroupTransform& t) {
  out += ", \"offset\": ";
  put(out, t.offset);
  out += ", \"rotation_deg\": ";
  put(out, t.rotation_deg);
  out += ", \"scale\": ";
  put(out, t.scale);
  if (t.pivot) {
    out += ", \"pivot\": ";
    put(out, *t.pivot);
  }
  out += ", \"time_offset\": ";
  put(out, t.time_offset);
  out += ", \"time_scale\": ";
  put(out, t.time_scale);
  if (t.time_pivot) {
    out += ", \"time_pivot\": ";
    put(out, *t.time_pivot);
  }
}
const char* sort_name(TrackSort s) {
  switch (s) {
    case TrackSort::index:
      return "index";
    case TrackSort::id:
      return "id";
    case TrackSort::x:
      return "x";
    case TrackSort::y:
      return "y";
    case TrackSort::axis:
      return "axis";
    case TrackSort::timing:
      return "timing";
    case TrackSort::end:
      return "end";
  }
  return "index";
}

}  // namespace

std::string op_name(const EditOp& op) {
  return std::visit(Overload{[](const MakeCageOp&) { return "make_cage"; },
                             [](const DeleteCageOp&) { return "delete_cage"; },
                             [](const DragOp&) { return "drag"; },
                             [](const TimeDragOp&) { return "time_drag"; },
                             [](const PinOp&) { return "pin"; },
                             [](const UnpinOp&) { return "unpin"; },
                             [](const MoveOp&) { return "move"; },
                             [](const ReleaseOp&) { return "release"; },
                             [](const CutOp&) { return "cut"; },
                             [](const MergeOp&) { return "merge"; },
                             [](const AppendOp&) { return "append"; },
                             [](const CropOp&) { return "crop"; },
                             [](const ConvertOp&) { return "convert"; },
                             [](const SortTracksOp&) { return "sort_tracks"; },
                             [](const MoveTrackOp&) { return "move_track"; },
                             [](const ResolveCollisionsOp&) { return "resolve_collisions"; },
                             [](const CopyOp&) { return "copy"; },
                             [](const PasteOp&) { return "paste"; },
                             [](const DuplicateWithVariationOp&) { return "duplicate_with_variation"; },
                             [](const TransformOp&) { return "transform"; },
                             [](const StitchOp&) { return "stitch"; },
                             [](const GenerateOp&) { return "generate"; },
                             [](const AddObstacleOp&) { return "add_obstacle"; },
                             [](const UntieOp&) { return "untie"; },
                             [](const FitOp&) { return "fit"; },
                             [](const SlowRegionOp&) { return "slow_region"; },
                             [](const UndoOp&) { return "undo"; },
                             [](const RedoOp&) { return "redo"; }},
                    op);
}

std::vector<ScriptOp> parse_ops(std::string_view text, const std::string& name) {
  return base::read_json_checked(name, [&] { return Reader(text, name).read(); });
}

std::vector<ScriptOp> load_ops(const std::string& path) { return parse_ops(base::read_file(path), path); }

std::string ops_to_json(const std::vector<EditOp>& ops) {
  std::string out = "{\"format\": \"troupe-ops\", \"version\": 1, \"ops\": [";
  for (std::size_t n = 0; n < ops.size(); ++n) {
    out += n ? ",\n  " : "\n  ";
    out += "{\"op\": \"" + op_name(ops[n]) + "\"";
    std::visit(
        Overload{
            [&](const MakeCageOp& o) {
              out += std::string(", \"domain\": \"") + domain_name(o.domain) + "\"";
              if (!o.lasso.empty()) {
                out += ", \"lasso\": ";
                put(out, o.lasso);
              } else {
                out += ", \"characters\": [";
                for (std::size_t k = 0; k < o.characters.size(); ++k)
                  out += (k ? ", " : "") + std::to_string(o.characters[k]);
                out += "]";
              }
              if (o.frame_from != -1 || o.frame_to != -1)
                out += ", \"frames\": [" + std::to_string(o.frame_from) + ", " + std::to_string(o.frame_to) + "]";
              out += ", \"margin\": ";
              put(out, o.margin);
              out += ", \"max_vertices\": " + std::to_string(o.max_vertices);
            },
            [&](const DeleteCageOp& o) { out += ", \"cage\": " + std::to_string(o.cage); },
            [&](const DragOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", ";
              put_handles(out, o.handles, false);
              out += ", \"steps\": " + std::to_string(o.steps) + ", \"release\": " + (o.release ? "true" : "false");
            },
            [&](const TimeDragOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", ";
              put_handles(out, o.handles, true);
              out += ", \"steps\": " + std::to_string(o.steps) + ", \"release\": " + (o.release ? "true" : "false");
            },
            [&](const PinOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", ";
              std::string h;
              put_handle(h, o.at, false, false);
              out += h.substr(1, h.size() - 2);
            },
            [&](const UnpinOp& o) { out += ", \"cage\": " + std::to_string(o.cage); },
            [&](const MoveOp& o) {
              out += ", \"to\": ";
              put(out, o.to);
            },
            [&](const ReleaseOp&) {},
            [&](const CutOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", \"polyline\": ";
              put(out, o.polyline);
            },
            [&](const MergeOp& o) {
              out += ", \"cages\": [" + std::to_string(o.a) + ", " + std::to_string(o.b) + "], \"margin\": ";
              put(out, o.margin);
              out += ", \"max_vertices\": " + std::to_string(o.max_vertices);
            },
            [&](const AppendOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", \"lasso\": ";
              put(out, o.lasso);
              out += ", \"margin\": ";
              put(out, o.margin);
              out += ", \"max_vertices\": " + std::to_string(o.max_vertices);
            },
            [&](const CropOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", \"lasso\": ";
              put(out, o.lasso);
              out += ", \"margin\": ";
              put(out, o.margin);
              out += ", \"max_vertices\": " + std::to_string(o.max_vertices);
            },
            [&](const ConvertOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", \"to\": \"" + domain_name(o.to) + "\", \"margin\": ";
              put(out, o.margin);
              out += ", \"max_vertices\": " + std::to_string(o.max_vertices);
            },
            [&](const SortTracksOp& o) {
              out += std::string(", \"by\": \"") + sort_name(o.by) + "\", \"axis\": ";
              put(out, o.axis);
            },
            [&](const MoveTrackOp& o) {
              out += ", \"character\": " + std::to_string(o.character) + ", \"row\": " + std::to_string(o.row);
            },
            [&](const ResolveCollisionsOp& o) {
              out += ", \"radius\": ";
              put(out, o.radius);
            },
            [&](const CopyOp& o) {
              if (o.characters.empty()) {
                out += ", \"cage\": " + std::to_string(o.cage);
                return;
              }
              out += ", \"characters\": [";
              for (std::size_t k = 0; k < o.characters.size(); ++k)
                out += (k ? ", " : "") + std::to_string(o.characters[k]);
              out += "]";
            },
            [&](const PasteOp& o) {
              put_transform(out, o.transform);
              out += std::string(", \"make_cage\": ") + (o.cage ? "true" : "false");
              if (o.first_id != 0) out += ", \"first_id\": " + std::to_string(o.first_id);
            },
            [&](const DuplicateWithVariationOp& o) {
              put_transform(out, o.transform);
              out += std::string(", \"make_cage\": ") + (o.cage ? "true" : "false");
              if (o.first_id != 0) out += ", \"first_id\": " + std::to_string(o.first_id);
              out += ", \"jitter\": ";
              put(out, o.variation.position);
              out += ", \"time_jitter\": ";
              put(out, o.variation.time);
              out += std::string(", \"vary_clip\": ") + (o.variation.clip ? "true" : "false");
              out += ", \"seed\": " + std::to_string(o.variation.seed);
            },
            [&](const TransformOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage);
              put_transform(out, o.transform);
            },
            [&](const StitchOp& o) {
              out += ", \"cages\": [" + std::to_string(o.from) + ", " + std::to_string(o.to) + "], \"gap\": ";
              put(out, o.gap);
            },
            [&](const GenerateOp& o) {
              out += ", \"kind\": \"" + std::string(generated_kind_name(o.kind)) +
                     "\", \"seed\": " + std::to_string(o.seed);
              put_transform(out, o.transform);
              out += std::string(", \"make_cage\": ") + (o.cage ? "true" : "false");
              if (o.first_id != 0) out += ", \"first_id\": " + std::to_string(o.first_id);
            },
            [&](const UntieOp& o) { out += ", \"cage\": " + std::to_string(o.cage); },
            [&](const FitOp& o) {
              out += ", \"cage\": " + std::to_string(o.cage) + ", \"axis\": ";
              put(out, std::vector<Vec2>{o.axis[0], o.axis[1]});
              out += ", \"curve\": ";
              put(out, o.curve);
              out += ", \"steps\": " + std::to_string(o.steps);
            },
            [&](const SlowRegionOp& o) {
              out += ", \"polygon\": ";
              put(out, o.polygon);
              out += ", \"speed_factor\": ";
              put(out, o.speed_factor);
              out += ", \"ramp\": ";
              put(out, o.ramp);
              if (!o.gait.empty())
                out += ", \"gait\": " +
                       nlohmann::json(o.gait).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
            },
            [&](const AddObstacleOp& o) {
              out += ", \"polygon\": ";
              put(out, o.polygon);
            },
            [&](const UndoOp&) {},
            [&](const RedoOp&) {}},
        ops[n]);
    out += "}";
  }
  out += "\n]}\n";
  return out;
}

}  // namespace troupe::crowd
