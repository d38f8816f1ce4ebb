#include "gui/ui_script.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_read.h"
#include "gui/script_json.h"

namespace troupe::gui {

using nlohmann::json;

namespace {

class Reader {
 public:
  Reader(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  std::vector<UiEvent> read() {
    const json doc = base::parse_json_strict(text_, name_);
    const json& events = script_event_list(doc, "troupe-ui-script",
                                           [&](const std::string& w, const std::string& what) { fail(w, what); });
    // Locations as json_line_of reads them: "events[k]" in the object form, "[k]" in a bare array.
    const std::string prefix = doc.is_object() ? "events" : "";
    std::vector<UiEvent> out;
    for (std::size_t k = 0; k < events.size(); ++k)
      out.push_back(event(events[k], prefix + "[" + std::to_string(k) + "]"));
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw_script_error(name_, base::json_line_of(text_, where), where, what);
  }

  double number(const json& j, const std::string& w) const {
    return script_number(j, w, [this](const std::string& at, const std::string& what) { fail(at, what); });
  }
  Vec2 pair(const json& j, const std::string& w) const {
    if (!j.is_array() || j.size() != 2) fail(w, "expected [x, y]");
    return {number(j[0], w + "[0]"), number(j[1], w + "[1]")};
  }
  long whole(const json& j, const std::string& w) const {
    const double v = number(j, w);
    if (v != std::floor(v) || std::fabs(v) > 1e15) fail(w, "expected a whole number");
    return static_cast<long>(v);
  }

  ScriptPoint point(const json& j, const std::string& w) const {
    ScriptPoint p;
    if (j.is_array()) {
      p.xy = pair(j, w);
      return p;
    }
    if (!j.is_object())
      fail(w,
           "expected a point: [x, y] pixels, {\"world\": [x, y]}, {\"track\": [t, row]}, {\"vertex\": [cage, k]} or "
           "{\"point\": [id, index]}");
    int kinds = 0;
    for (const auto& [key, value] : j.items()) {
      const std::string kw = w + "." + key;
      if (key == "world") {
        p.kind = ScriptPoint::Kind::world, p.xy = pair(value, kw), ++kinds;
      } else if (key == "track") {
        p.kind = ScriptPoint::Kind::track, p.xy = pair(value, kw), ++kinds;
      } else if (key == "vertex") {
        const Vec2 v = pair(value, kw);
        p.kind = ScriptPoint::Kind::vertex, p.cage = static_cast<int>(whole(value[0], kw + "[0]")),
        p.vertex = static_cast<int>(whole(value[1], kw + "[1]")), ++kinds;
        (void)v;
      } else if (key == "point") {
        pair(value, kw);
        p.kind = ScriptPoint::Kind::path_point, p.character = whole(value[0], kw + "[0]"),
        p.index = static_cast<int>(whole(value[1], kw + "[1]")), ++kinds;
      } else if (key == "pixels") {
        p.xy = pair(value, kw), ++kinds;
      } else if (key == "by") {
        p.by = pair(value, kw);
      } else {
        fail(kw, "unknown key \"" + key + "\" (expected world, track, vertex, point, pixels or by)");
      }
    }
    if (kinds != 1) fail(w, "expected exactly one of \"pixels\", \"world\", \"track\", \"vertex\" or \"point\"");
    return p;
  }

  int button(const json& e, const std::string& w) const {
    if (!e.contains("button")) return kLeft;
    const json& b = e["button"];
    if (b == "left") return kLeft;
    if (b == "right") return kRight;
    if (b == "middle") return kMiddle;
    fail(w + ".button", "expected \"left\", \"right\" or \"middle\"");
  }
  int mods(const json& e, const std::string& w) const {
    if (!e.contains("mods")) return 0;
    const json& m = e["mods"];
    if (!m.is_array()) fail(w + ".mods", "expected an array such as [\"shift\", \"ctrl\"]");
    int bits = 0;
    for (const auto& x : m) {
      if (x == "shift")
        bits |= kShift;
      else if (x == "ctrl")
        bits |= kCtrl;
      else if (x == "alt")
        bits |= kAlt;
      else
        fail(w + ".mods", "expected \"shift\", \"ctrl\" or \"alt\"");
    }
    return bits;
  }
  std::string text(const json& j, const std::string& w) const {
    if (!j.is_string() || j.get<std::string>().empty()) fail(w, "expected a non-empty string");
    return j.get<std::string>();
  }

  void only(const json& e, const std::string& w, std::initializer_list<const char*> keys) const {
    for (const auto& [key, value] : e.items()) {
      bool ok = false;
      for (const char* k : keys) ok = ok || key == k;
      if (!ok) fail(w + "." + key, "unknown key \"" + key + "\" for this event");
    }
  }

  UiEvent event(const json& e, const std::string& w) const {
    if (!e.is_object() || e.empty()) fail(w, "expected an event object such as {\"key\": \"ctrl+z\"}");
    UiEvent ev{};
    ev.line = base::json_line_of(text_, w);
    using K = UiEvent::Kind;
    if (e.contains("down") || e.contains("up") || e.contains("move")) {
      const char* key = e.contains("down") ? "down" : e.contains("up") ? "up" : "move";
      ev.kind = e.contains("down") ? K::down : e.contains("up") ? K::up : K::move;
      only(e, w, {key, "button", "mods"});
      ev.points.push_back(point(e[key], w + "." + key));
      ev.button = button(e, w);
      ev.mods = mods(e, w);
      return ev;
    }
    if (e.contains("drag")) {
      ev.kind = K::drag;
      only(e, w, {"drag", "steps", "button", "mods"});
      const json& d = e["drag"];
      if (!d.is_array() || d.size() < 2) fail(w + ".drag", "expected at least 2 points");
      if (d.size() > 10001) fail(w + ".drag", "expected at most 10001 points (10000 segments)");
      for (std::size_t k = 0; k < d.size(); ++k)
        ev.points.push_back(point(d[k], w + ".drag[" + std::to_string(k) + "]"));
      if (e.contains("steps")) {
        const long s = whole(e["steps"], w + ".steps");
        if (s < 1 || s > 100000) fail(w + ".steps", "expected 1 … 100000 moves per segment");
        // The player counts a drag's actions in an int: press, every move, release.
        if (s * static_cast<long>(d.size() - 1) > 1'000'000)
          fail(w + ".steps", "expected at most 1000000 moves in all (" + std::to_string(d.size() - 1) + " segments × " +
                                 std::to_string(s) + " steps)");
        ev.steps = static_cast<int>(s);
      }
      ev.button = button(e, w);
      ev.mods = mods(e, w);
      return ev;
    }
    if (e.contains("scroll")) {
      ev.kind = K::scroll;
      only(e, w, {"scroll", "clicks"});
      ev.points.push_back(point(e["scroll"], w + ".scroll"));
      ev.number = e.contains("clicks") ? number(e["clicks"], w + ".clicks") : 1;
      return ev;
    }
    const auto single = [&](const char* key, K kind) {
      only(e, w, {key});
      ev.kind = kind;
      return e[key];
    };
    if (e.contains("key")) return ev.text = text(single("key", K::key), w + ".key"), ev;
    if (e.contains("tool")) {
      ev.text = text(single("tool", K::tool), w + ".tool");
      if (ev.text != "select" && ev.text != "lasso" && ev.text != "cut" && ev.text != "pin")
        fail(w + ".tool", "expected \"select\", \"lasso\", \"cut\" or \"pin\"");
      return ev;
    }
    if (e.contains("command")) {
      ev.text = text(single("command", K::command), w + ".command");
      static const char* known[] = {"resolve_collisions",
                                    "check_collisions",
                                    "save",
                                    "fit",
                                    "merge",
                                    "convert",
                                    "delete",
                                    "unpin",
                                    "copy",
                                    "paste",
                                    "duplicate",
                                    "stitch",
                                    "undo",
                                    "redo",
                                    "play",
                                    "pause"};
      bool ok = false;
      for (const char* k : known) ok = ok || ev.text == k;
      if (!ok) fail(w + ".command", "unknown command \"" + ev.text + "\"");
      return ev;
    }
    if (e.contains("time")) return ev.number = number(single("time", K::time), w + ".time"), ev;
    if (e.contains("frames")) {
      const long n = whole(single("frames", K::frames), w + ".frames");
      if (n < 1 || n > 10'000'000) fail(w + ".frames", "expected 1 … 10000000 frames");
      ev.number = static_cast<double>(n);
      return ev;
    }
    if (e.contains("screenshot")) return ev.text = text(single("screenshot", K::screenshot), w + ".screenshot"), ev;
    if (e.contains("export")) {
      const json& x = single("export", K::export_);
      if (!x.is_object()) fail(w + ".export", "expected {\"gltf\": FILE, \"bvh\": FOLDER} (either or both)");
      only(x, w + ".export", {"gltf", "bvh"});
      if (x.contains("gltf")) ev.text = text(x["gltf"], w + ".export.gltf");
      if (x.contains("bvh")) ev.text2 = text(x["bvh"], w + ".export.bvh");
      if (ev.text.empty() && ev.text2.empty()) fail(w + ".export", "expected \"gltf\" or \"bvh\"");
      return ev;
    }
    if (e.contains("save_edit_script"))
      return ev.text = text(single("save_edit_script", K::save_edit_script), w + ".save_edit_script"), ev;
    fail(w,
         "unknown event (expected down, move, up, drag, scroll, key, tool, command, time, frames, screenshot, "
         "save_edit_script or export)");
  }

  std::string_view text_;
  std::string name_;
};

}  // namespace

std::vector<UiEvent> parse_ui_script(std::string_view text, const std::string& name) {
  return base::read_json_checked(name, [&] { return Reader(text, name).read(); });
}

std::vector<UiEvent> load_ui_script(const std::string& path) { return parse_ui_script(base::read_file(path), path); }

Vec2 resolve_point(const CrowdEditor& editor, const ScriptPoint& p) {
  Vec2 at = p.xy;
  const crowd::Scene& s = editor.scene();
  switch (p.kind) {
    case ScriptPoint::Kind::pixels:
      break;
    case ScriptPoint::Kind::world:
      at = editor.view().to_screen(p.xy);
      break;
    case ScriptPoint::Kind::track:
      at = editor.time_view().to_screen(p.xy);
      break;
    case ScriptPoint::Kind::vertex:
      if (p.cage < 0 || p.cage >= static_cast<int>(s.cages.size()) || p.vertex < 0 ||
          p.vertex >= static_cast<int>(s.cages[static_cast<std::size_t>(p.cage)].boundary.size()))
        throw base::Error("script: no vertex " + std::to_string(p.vertex) + " of cage " + std::to_string(p.cage));
      at = editor.view_of(s.cages[static_cast<std::size_t>(p.cage)].domain)
               .to_screen(s.cages[static_cast<std::size_t>(p.cage)].boundary[static_cast<std::size_t>(p.vertex)]);
      break;
    case ScriptPoint::Kind::path_point: {
      bool found = false;
      for (const auto& c : s.characters)
        if (c.id == p.character && p.index >= 0 && p.index < static_cast<int>(c.path.size()))
          at = editor.view().to_screen(c.path[static_cast<std::size_t>(p.index)]), found = true;
      if (!found)
        throw base::Error("script: no path point " + std::to_string(p.index) + " of character " +
                          std::to_string(p.character));
      break;
    }
  }
  return at + p.by;
}

namespace {

void run_command(CrowdEditor& ed, const std::string& c) {
  if (c == "resolve_collisions")
    ed.resolve_collisions();
  else if (c == "check_collisions")
    ed.check_collisions();
  else if (c == "save")
    ed.save();
  else if (c == "fit")
    ed.fit_view();
  else if (c == "merge")
    ed.merge_selected_cages();
  else if (c == "convert")
    ed.convert_selected_cage();
  else if (c == "delete")
    ed.delete_selected_cage();
  else if (c == "unpin")
    ed.unpin_selected_cage();
  else if (c == "copy")
    ed.copy_selected_cage();
  else if (c == "paste")
    ed.paste_at_mouse(false);
  else if (c == "duplicate")
    ed.paste_at_mouse(true);
  else if (c == "stitch")
    ed.stitch_selected_cages();
  else if (c == "undo")
    ed.undo();
  else if (c == "redo")
    ed.redo();
  else if (c == "play")
    ed.playing = true;
  else if (c == "pause")
    ed.playing = false;
}

Tool tool_of(const std::string& t) {
  if (t == "lasso") return Tool::lasso;
  if (t == "cut") return Tool::cut;
  if (t == "pin") return Tool::pin;
  return Tool::select;
}

}  // namespace

bool UiScriptPlayer::step(CrowdEditor& ed, std::string& screenshot) {
  screenshot.clear();
  if (next_ >= events_.size()) return false;
  const UiEvent& e = events_[next_];
  using K = UiEvent::Kind;
  bool finished = true;
  try {
    switch (e.kind) {
      case K::down:
        ed.mouse_down(resolve_point(ed, e.points[0]), e.button, e.mods);
        break;
      case K::move:
        ed.mouse_move(resolve_point(ed, e.points[0]));
        break;
      case K::up:
        ed.mouse_up(resolve_point(ed, e.points[0]), e.button);
        break;
      case K::scroll:
        ed.scroll(resolve_point(ed, e.points[0]), e.number);
        break;
      case K::key:
        ed.key(e.text);
        break;
      case K::tool:
        ed.set_tool(tool_of(e.text));
        break;
      case K::command:
        run_command(ed, e.text);
        break;
      case K::time:
        ed.set_time(e.number);
        break;
      case K::screenshot:
        screenshot = e.text;
        break;
      case K::save_edit_script:
        ed.save_edit_script(e.text);
        break;
      case K::export_:
        // Frame 0 starts it; the event lasts until the export is done.
        if (sub_++ == 0) {
          if (!ed.start_export(e.text2, e.text)) throw base::Error(ed.message());
          finished = false;
        } else {
          finished = !ed.poll_export();
          if (finished && ed.message_is_error()) throw base::Error(ed.message());
        }
        break;
      case K::frames:
        finished = ++sub_ >= static_cast<int>(e.number);
        break;
      case K::drag: {
        // Frame 0: press at the first point; then `steps` moves per
        // segment; the last frame releases. Points are resolved when the
        // press happens, so a vertex target means where it was then.
        const int segments = static_cast<int>(e.points.size()) - 1;
        const int total = 1 + segments * e.steps + 1;
        if (sub_ == 0) {
          drag_points_.clear();
          for (const auto& p : e.points) drag_points_.push_back(resolve_point(ed, p));
          ed.mouse_down(drag_points_[0], e.button, e.mods);
        } else if (sub_ < total - 1) {
          const int k = sub_ - 1, seg = k / e.steps, s = k % e.steps + 1;
          const Vec2 a = drag_points_[static_cast<std::size_t>(seg)],
                     b = drag_points_[static_cast<std::size_t>(seg) + 1];
          ed.mouse_move(a + (static_cast<double>(s) / e.steps) * (b - a));
        } else {
          ed.mouse_up(drag_points_.back(), e.button);
        }
        finished = ++sub_ >= total;
        break;
      }
    }
  } catch (const base::Error& err) {
    throw base::Error("script line " + std::to_string(e.line) + ": " + err.what());
  }
  if (finished) ++next_, sub_ = 0;
  return true;
}

}  // namespace troupe::gui
