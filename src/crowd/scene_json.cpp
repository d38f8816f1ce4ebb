#include "crowd/scene_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_read.h"
#include "base/text.h"

namespace troupe::crowd {

using json = nlohmann::json;
using base::ParseError;

namespace {

constexpr const char* kFormat = "troupe-scene";

// ---------------------------------------------------------------- writing

void put(std::string& out, double v) {
  if (v == 0 && std::signbit(v)) {
    out += "-0.0";  // "-0" would read back as the integer 0
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back to the same bits
  out.append(buf, r.ptr);
}

template <typename Int>
void put_int(std::string& out, Int v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void put(std::string& out, Vec2 p) {
  out += '[';
  put(out, p.x);
  out += ',';
  put(out, p.y);
  out += ']';
}

void put_string(std::string& out, const std::string& s, const char* what) {
  try {
    out += json(s).dump();
  } catch (const json::type_error&) {
    throw base::Error("cannot write the scene: " + std::string(what) +
                      " is not valid UTF-8: " + base::escape_control(s));
  }
}

void put_points(std::string& out, const std::vector<Vec2>& pts) {
  out += '[';
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (k > 0) out += ',';
    put(out, pts[k]);
  }
  out += ']';
}

std::string describe(const json& j) {
  std::string s = j.dump();
  if (s.size() <= 40) return s;
  if (j.is_string()) return "a string of " + std::to_string(j.get_ref<const std::string&>().size()) + " bytes";
  if (j.is_array()) return "an array of " + std::to_string(j.size()) + " elements";
  if (j.is_object()) return "an object";
  return s.substr(0, 40) + "...";
}

std::string at(const std::string& base, std::size_t k) { return base + "[" + std::to_string(k) + "]"; }
std::string dot(const std::string& base, const char* key) { return base.empty() ? key : base + "." + key; }

class Reader {
 public:
  Reader(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw base::ParseError(name_, base::json_line_of(text_, where), where.empty() ? what : where + ": " + what);
  }

  Scene read() {
    const json doc = base::parse_json_strict(text_, name_);
    return scene(doc);
  }

 private:
  Scene scene(const json& doc) const {
    if (!doc.is_object()) fail("", "expected a JSON object (a troupe scene), got " + describe(doc));
    const auto format = doc.find("format");
    if (format == doc.end())
      fail("",
           std::string("missing required key \"format\" (expected a troupe scene, \"format\": \"") + kFormat + "\")");
    if (!format->is_string() || format->get_ref<const std::string&>() != kFormat)
      fail("format", std::string("expected \"") + kFormat + "\", got " + describe(*format));
    const int version = whole<int>(required(doc, "version", ""), "version");
    if (version > kSceneVersion)
      fail("version", "version " + std::to_string(version) + " is newer than this troupe reads (" +
                          std::to_string(kSceneVersion) + ")");
    if (version < 1)
      fail("version", "version " + std::to_string(version) + " is not a scene version (this troupe reads " +
                          std::to_string(kSceneVersion) + ")");
    known(doc, "",
          {"format", "version", "fps", "source", "characters", "spatial", "temporal", "obstacles", "regions", "cages",
           "track_order"});

    Scene s;
    s.fps = number(required(doc, "fps", ""), "fps");
    if (const auto it = doc.find("source"); it != doc.end()) s.source = string(*it, "source");

    const json& chars = array(required(doc, "characters", ""), "characters");
    s.characters.reserve(chars.size());
    for (std::size_t n = 0; n < chars.size(); ++n) s.characters.push_back(character(chars[n], at("characters", n)));

    if (const auto it = doc.find("spatial"); it != doc.end()) {
      const json& arr = array(*it, "spatial");
      s.spatial.reserve(arr.size());
      for (std::size_t n = 0; n < arr.size(); ++n) {
        const std::string w = at("spatial", n);
        const json& o = object(arr[n], w);
        known(o, w, {"a", "i", "b", "j", "c", "d"});
        SpatialInteraction si;
        ends(o, w, si);
        const Vec2 c = point(required(o, "c", w), dot(w, "c"), "[cx, cy]");
        const Vec2 d = point(required(o, "d", w), dot(w, "d"), "[dx, dy]");
        si.cx = c.x, si.cy = c.y, si.dx = d.x, si.dy = d.y;
        s.spatial.push_back(si);
      }
    }
    if (const auto it = doc.find("temporal"); it != doc.end()) {
      const json& arr = array(*it, "temporal");
      s.temporal.reserve(arr.size());
      for (std::size_t n = 0; n < arr.size(); ++n) {
        const std::string w = at("temporal", n);
        const json& o = object(arr[n], w);
        known(o, w, {"a", "i", "b", "j", "g"});
        TemporalInteraction ti;
        ends(o, w, ti);
        ti.g = number(required(o, "g", w), dot(w, "g"));
        s.temporal.push_back(ti);
      }
    }
    if (const auto it = doc.find("obstacles"); it != doc.end()) {
      const json& arr = array(*it, "obstacles");
      s.obstacles.reserve(arr.size());
      for (std::size_t n = 0; n < arr.size(); ++n) {
        const std::string w = at("obstacles", n);
        const json& o = object(arr[n], w);
        known(o, w, {"polygon"});
        Obstacle ob;
        ob.polygon = points(required(o, "polygon", w), dot(w, "polygon"));
        s.obstacles.push_back(std::move(ob));
      }
    }
    if (const auto it = doc.find("regions"); it != doc.end()) {
      const json& arr = array(*it, "regions");
      s.regions.reserve(arr.size());
      for (std::size_t n = 0; n < arr.size(); ++n) {
        const std::string w = at("regions", n);
        const json& o = object(arr[n], w);
        known(o, w, {"polygon", "speed_factor", "ramp", "gait"});
        Region g;
        g.polygon = points(required(o, "polygon", w), dot(w, "polygon"));
        if (const auto f = o.find("speed_factor"); f != o.end()) g.speed_factor = number(*f, dot(w, "speed_factor"));
        if (const auto f = o.find("ramp"); f != o.end()) g.ramp = number(*f, dot(w, "ramp"));
        if (const auto f = o.find("gait"); f != o.end()) g.gait = string(*f, dot(w, "gait"));
        s.regions.push_back(std::move(g));
      }
    }
    if (const auto it = doc.find("cages"); it != doc.end()) {
      const json& arr = array(*it, "cages");
      s.cages.reserve(arr.size());
      for (std::size_t n = 0; n < arr.size(); ++n) {
        const std::string w = at("cages", n);
        const json& o = object(arr[n], w);
        known(o, w, {"domain", "boundary"});
        CageShape c;
        const std::string d = string(required(o, "domain", w), dot(w, "domain"));
        if (d == "space")
          c.domain = CageDomain::space;
        else if (d == "time")
          c.domain = CageDomain::time;
        else
          fail(dot(w, "domain"), "expected \"space\" or \"time\", got \"" + d + "\"");
        c.boundary = points(required(o, "boundary", w), dot(w, "boundary"));
        s.cages.push_back(std::move(c));
      }
    }
    if (const auto it = doc.find("track_order"); it != doc.end()) {
      const json& arr = array(*it, "track_order");
      s.track_order.reserve(arr.size());
      for (std::size_t n = 0; n < arr.size(); ++n) s.track_order.push_back(whole<int>(arr[n], at("track_order", n)));
    }

    try {
      validate(s);
    } catch (const SceneError& e) {
      throw base::ParseError(name_, base::json_line_of(text_, e.where()),
                             std::string(e.what()) + " (at " + e.where() + ")");
    }
    return s;
  }

  Character character(const json& j, const std::string& w) const {
    const json& o = object(j, w);
    known(o, w, {"id", "start_frame", "clip", "heading_offset_deg", "clip_phase_s", "path", "time"});
    Character c;
    c.id = whole<long>(required(o, "id", w), dot(w, "id"));
    c.start_frame = whole<int>(required(o, "start_frame", w), dot(w, "start_frame"));
    if (const auto it = o.find("clip"); it != o.end()) c.clip = string(*it, dot(w, "clip"));
    if (const auto it = o.find("heading_offset_deg"); it != o.end())
      c.heading_offset_deg = number(*it, dot(w, "heading_offset_deg"));
    if (const auto it = o.find("clip_phase_s"); it != o.end()) c.clip_phase_s = number(*it, dot(w, "clip_phase_s"));
    c.path = points(required(o, "path", w), dot(w, "path"));
    const std::string tw = dot(w, "time");
    const json& track = array(required(o, "time", w), tw);
    c.time.reserve(track.size());
    for (std::size_t k = 0; k < track.size(); ++k) {
      const json& t = track[k];
      if (!finite_number(t)) fail(at(tw, k), "expected a finite number (seconds), got " + describe(t));
      c.time.push_back(t.get<double>());
    }
    return c;
  }

  template <typename Interaction>
  void ends(const json& o, const std::string& w, Interaction& it) const {
    it.a = whole<int>(required(o, "a", w), dot(w, "a"));
    it.i = whole<int>(required(o, "i", w), dot(w, "i"));
    it.b = whole<int>(required(o, "b", w), dot(w, "b"));
    it.j = whole<int>(required(o, "j", w), dot(w, "j"));
  }

  static bool finite_number(const json& j) { return j.is_number() && std::isfinite(j.get<double>()); }

  const json& required(const json& o, const char* key, const std::string& w) const {
    const auto it = o.find(key);
    if (it == o.end()) fail(w, std::string("missing required key \"") + key + "\"");
    return *it;
  }

  void known(const json& o, const std::string& w, std::initializer_list<const char*> keys) const {
    for (const auto& item : o.items()) {
      const std::string& k = item.key();
      if (std::none_of(keys.begin(), keys.end(), [&](const char* key) { return k == key; })) {
        std::string list;
        for (const char* key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
        fail(w, "unknown key \"" + base::escape_control(k) + "\" (expected " + list + ")");
      }
    }
  }

  const json& object(const json& j, const std::string& w) const {
    if (!j.is_object()) fail(w, "expected an object, got " + describe(j));
    return j;
  }

  const json& array(const json& j, const std::string& w) const {
    if (!j.is_array()) fail(w, "expected an array, got " + describe(j));
    return j;
  }

  double number(const json& j, const std::string& w) const {
    if (!finite_number(j)) fail(w, "expected a finite number, got " + describe(j));
    return j.get<double>();
  }

  std::string string(const json& j, const std::string& w) const {
    if (!j.is_string()) fail(w, "expected a string, got " + describe(j));
    return j.get<std::string>();
  }

  template <typename Int>
  Int whole(const json& j, const std::string& w) const {
    if (j.is_number_unsigned()) {
      const auto v = j.get<std::uint64_t>();
      if (std::in_range<Int>(v)) return static_cast<Int>(v);
    } else if (j.is_number_integer()) {
      const auto v = j.get<std::int64_t>();
      if (std::in_range<Int>(v)) return static_cast<Int>(v);
    } else {
      fail(w, "expected a whole number, got " + describe(j));
    }
    fail(w, "expected a whole number from " + std::to_string(std::numeric_limits<Int>::min()) + " to " +
                std::to_string(std::numeric_limits<Int>::max()) + ", got " + describe(j));
  }

  Vec2 point(const json& j, const std::string& w, const char* shape) const {
    if (!j.is_array() || j.size() != 2 || !finite_number(j[0]) || !finite_number(j[1]))
      fail(w, std::string("expected ") + shape + " of two finite numbers, got " + describe(j));
    return {j[0].get<double>(), j[1].get<double>()};
  }

  std::vector<Vec2> points(const json& j, const std::string& w) const {
    const json& arr = array(j, w);
    std::vector<Vec2> out;
    out.reserve(arr.size());
    for (std::size_t k = 0; k < arr.size(); ++k) {
      const json& p = arr[k];
      if (!p.is_array() || p.size() != 2 || !finite_number(p[0]) || !finite_number(p[1]))
        fail(at(w, k), "expected [x, y] of two finite numbers, got " + describe(p));
      out.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    return out;
  }

  std::string_view text_;
  const std::string& name_;
};

}  // namespace

std::string scene_to_json(const Scene& s) {
  validate(s);
  std::string out;
  out.reserve(static_cast<std::size_t>(s.path_points()) * 64 + 4096);
  out += "{\n  \"format\": \"";
  out += kFormat;
  out += "\",\n  \"version\": ";
  put_int(out, kSceneVersion);
  out += ",\n  \"fps\": ";
  put(out, s.fps);
  out += ",\n  \"source\": ";
  put_string(out, s.source, "source");
  out += ",\n  \"characters\": [";
  for (std::size_t n = 0; n < s.characters.size(); ++n) {
    const Character& c = s.characters[n];
    out += n == 0 ? "\n" : ",\n";
    out += "    {\"id\": ";
    put_int(out, c.id);
    out += ", \"start_frame\": ";
    put_int(out, c.start_frame);
    out += ", \"clip\": ";
    put_string(out, c.clip, ("the clip of character " + std::to_string(n)).c_str());
    out += ", \"heading_offset_deg\": ";
    put(out, c.heading_offset_deg);
    if (c.clip_phase_s != 0 ||
        std::signbit(c.clip_phase_s)) {  // written when set, so scenes without phases read as before
      out += ", \"clip_phase_s\": ";
      put(out, c.clip_phase_s);
    }
    out += ",\n     \"path\": ";
    put_points(out, c.path);
    out += ",\n     \"time\": [";
    for (std::size_t k = 0; k < c.time.size(); ++k) {
      if (k > 0) out += ',';
      put(out, c.time[k]);
    }
    out += "]}";
  }
  out += s.characters.empty() ? "],\n" : "\n  ],\n";
  const auto ends = [&](const auto& it) {
    out += "    {\"a\": ";
    put_int(out, it.a);
    out += ", \"i\": ";
    put_int(out, it.i);
    out += ", \"b\": ";
    put_int(out, it.b);
    out += ", \"j\": ";
    put_int(out, it.j);
  };
  out += "  \"spatial\": [";
  for (std::size_t n = 0; n < s.spatial.size(); ++n) {
    const SpatialInteraction& it = s.spatial[n];
    out += n == 0 ? "\n" : ",\n";
    ends(it);
    out += ", \"c\": ";
    put(out, Vec2{it.cx, it.cy});
    out += ", \"d\": ";
    put(out, Vec2{it.dx, it.dy});
    out += '}';
  }
  out += s.spatial.empty() ? "],\n" : "\n  ],\n";
  out += "  \"temporal\": [";
  for (std::size_t n = 0; n < s.temporal.size(); ++n) {
    const TemporalInteraction& it = s.temporal[n];
    out += n == 0 ? "\n" : ",\n";
    ends(it);
    out += ", \"g\": ";
    put(out, it.g);
    out += '}';
  }
  out += s.temporal.empty() ? "],\n" : "\n  ],\n";
  out += "  \"obstacles\": [";
  for (std::size_t n = 0; n < s.obstacles.size(); ++n) {
    out += n == 0 ? "\n" : ",\n";
    out += "    {\"polygon\": ";
    put_points(out, s.obstacles[n].polygon);
    out += '}';
  }
  out += s.obstacles.empty() ? "],\n" : "\n  ],\n";
  if (!s.regions.empty()) {  // written only when there are some, so older scenes stay as they were
    out += "  \"regions\": [";
    for (std::size_t n = 0; n < s.regions.size(); ++n) {
      const Region& g = s.regions[n];
      out += n == 0 ? "\n" : ",\n";
      out += "    {\"polygon\": ";
      put_points(out, g.polygon);
      out += ", \"speed_factor\": ";
      put(out, g.speed_factor);
      out += ", \"ramp\": ";
      put(out, g.ramp);
      out += ", \"gait\": ";
      put_string(out, g.gait, ("the gait of region " + std::to_string(n)).c_str());
      out += '}';
    }
    out += "\n  ],\n";
  }
  out += "  \"cages\": [";
  for (std::size_t n = 0; n < s.cages.size(); ++n) {
    out += n == 0 ? "\n" : ",\n";
    out += s.cages[n].domain == CageDomain::space ? "    {\"domain\": \"space\", \"boundary\": "
                                                  : "    {\"domain\": \"time\", \"boundary\": ";
    put_points(out, s.cages[n].boundary);
    out += '}';
  }
  out += s.cages.empty() ? "],\n" : "\n  ],\n";
  out += "  \"track_order\": [";
  for (std::size_t n = 0; n < s.track_order.size(); ++n) {
    if (n > 0) out += ',';
    put_int(out, s.track_order[n]);
  }
  out += "]\n}\n";
  return out;
}

Scene scene_from_json(std::string_view text, const std::string& source_name) {
  return base::read_json_checked(source_name, [&] { return Reader(text, source_name).read(); });
}

void save_scene(const Scene& scene, const std::string& path) { base::write_file_atomic(path, scene_to_json(scene)); }

Scene load_scene(const std::string& path) { return scene_from_json(base::read_file(path), path); }

}  // namespace troupe::crowd
