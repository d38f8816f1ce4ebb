// UI scripts: recorded or hand-written user input for the editor's
// headless runs (`troupe edit SCENE --script FILE`): mouse presses, moves,
// releases, drags, wheel, keys, tool changes, commands, idle frames and
// screenshots, replayed one action per frame through the same handlers the
// window's callbacks call. The format:
//
//   {"format": "troupe-ui-script", "version": 1, "events": [
//     {"key": "l"},
//     {"drag": [[400, 300], [700, 300], [700, 600], [400, 600]], "steps": 5},
//     {"tool": "select"},
//     {"drag": [{"vertex": [0, 3]}, {"vertex": [0, 3], "by": [60, -20]}], "steps": 12},
//     {"key": "ctrl+z"}, {"key": "ctrl+shift+z"},
//     {"frames": 3},
//     {"screenshot": "after.png"}
//   ]}
//
// A point is [x, y] window pixels, {"world": [x, y]} metres on the ground,
// {"track": [t, row]} in the time-track panel (seconds, row), {"vertex":
// [cage, k]} (where that cage vertex is on screen when the event runs, in
// its panel) or {"point": [character id, index]}; any of them with "by":
// [dx, dy] pixels added. Events:
//   {"down": P, "button": "left"|"right"|"middle", "mods": ["shift", "ctrl", "alt"]}
//   {"move": P}   {"up": P, "button": …}
//   {"drag": [P0, P1, …], "steps": N, "button": …, "mods": […]}: press at P0,
//       N moves along each segment, release at the last point
//   {"scroll": P, "clicks": c}   {"key": "ctrl+z"}   {"tool": "lasso"}
//   {"command": "resolve_collisions" | "check_collisions" | "save" | "fit" |
//       "merge" | "convert" | "delete" | "unpin" | "undo" | "redo" | "play" | "pause"}
//   {"time": seconds}   {"frames": N}   {"screenshot": "file.png"}
//   {"save_edit_script": "ops.json"}
//   {"export": {"gltf": "crowd.glb", "bvh": "folder"}}: full-body export (either or both); the
//       script waits until it is written
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gui/crowd_editor.h"

namespace troupe::gui {

struct ScriptPoint {
  enum class Kind { pixels, world, track, vertex, path_point } kind = Kind::pixels;
  Vec2 xy;  // pixels, metres, or (seconds, row)
  int cage = 0, vertex = 0;
  long character = 0;
  int index = 0;
  Vec2 by;  // pixels added
};

struct UiEvent {
  enum class Kind {
    down,
    move,
    up,
    drag,
    scroll,
    key,
    tool,
    command,
    time,
    frames,
    screenshot,
    save_edit_script,
    export_
  } kind;
  std::vector<ScriptPoint> points;  // down/move/up/scroll: one; drag: ≥ 2
  int steps = 10;                   // drag: moves per segment
  int button = kLeft;
  int mods = 0;
  double number = 0;  // scroll clicks, time seconds, frames
  std::string text;   // key chord, tool, command, file; export: the glTF file
  std::string text2;  // export: the BVH folder
  long line = 0;      // where it is in the script
};

// Parses a script; throws base::ParseError naming the file, the line and
// what was expected ("ui.json:4: events[2].drag: expected at least 2 points").
std::vector<UiEvent> parse_ui_script(std::string_view text, const std::string& name);
std::vector<UiEvent> load_ui_script(const std::string& path);

// Where a script point is on screen now.
Vec2 resolve_point(const CrowdEditor& editor, const ScriptPoint& p);

// Plays a script one action per frame.
class UiScriptPlayer {
 public:
  explicit UiScriptPlayer(std::vector<UiEvent> events) : events_(std::move(events)) {}
  // Runs the next action on the editor. Returns false when the script is
  // done. `screenshot` is set to a file name when the action asks for one
  // (the window takes it after drawing this frame). Errors of the editor
  // (a failed op) do not stop the script; they show in editor.message().
  bool step(CrowdEditor& editor, std::string& screenshot);
  bool done() const { return next_ >= events_.size(); }

 private:
  std::vector<UiEvent> events_;
  std::size_t next_ = 0;
  int sub_ = 0;                    // progress inside a drag or a frames event
  std::vector<Vec2> drag_points_;  // the drag's points on screen, resolved at its press
};

}  // namespace troupe::gui
