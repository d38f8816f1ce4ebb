// The scene file format (docs/crowd.md, "Scene format"): one JSON object,
//
//   {"format": "troupe-scene", "version": 1, "fps": 30, "source": "...",
//    "characters": [{"id": 1, "start_frame": 0, "clip": "...", "heading_offset_deg": 0,
//                    "path": [[x, y], ...], "time": [t, ...]}, ...],
//    "spatial":   [{"a": 0, "i": 5, "b": 1, "j": 5, "c": [cx, cy], "d": [dx, dy]}, ...],
//    "temporal":  [{"a": 0, "i": 5, "b": 1, "j": 5, "g": 0}, ...],
//    "obstacles": [{"polygon": [[x, y], ...]}, ...]}
//
// with the fields of scene.h (metres, seconds, 0-based character and path
// point indices). Required: "format" (exactly "troupe-scene"), "version"
// (kSceneVersion; older or newer ones are refused), "fps", "characters", and
// in each character "id", "start_frame", "path", "time"; in each interaction
// and obstacle every key. Optional, with these defaults: "source" "",
// "spatial", "temporal", "obstacles" [], "clip" "", "heading_offset_deg" 0.
// Unknown and duplicate keys are errors. Whole numbers (id, start_frame,
// a, i, b, j, version) must be written without a fraction or exponent; every
// number must be finite (JSON has no NaN; 1e999 and null are refused).
//
// The writer puts one character, interaction or obstacle per line (its path
// and time track each on a line of their own) and every double as the
// shortest decimal that reads back to the same bits (-0 as -0.0), so
// save → load gives a Scene equal to the one saved, bit for bit.
#pragma once

#include <string>
#include <string_view>

#include "crowd/scene.h"

namespace troupe::crowd {

// The scene as JSON text (the format above), ending in a newline. Runs
// validate() first, so it never writes a file the reader refuses; throws
// base::Error (SceneError) for an invalid scene and for a source or clip
// string that is not valid UTF-8.
std::string scene_to_json(const Scene& scene);

// Reads a scene from JSON text. Throws base::ParseError with file
// `source_name`, the line (when it is tied to one; 0 otherwise) and what was
// expected where, e.g. "s.json:14: characters[3].path[12]: expected [x, y]
// of two finite numbers, got [1,null]"; for a scene that parses but fails
// validate(), its message and the JSON location, e.g. "s.json:40: spatial
// interaction 0: b = 7 names no character (the scene has 2) (at spatial[0].b)".
Scene scene_from_json(std::string_view text, const std::string& source_name);

// Writes scene_to_json(scene) to `path` atomically (a temporary file renamed
// over the target): on any failure it throws base::Error and an existing
// file at `path` is left as it was.
void save_scene(const Scene& scene, const std::string& path);

// Reads a scene file; throws base::ParseError naming `path`.
Scene load_scene(const std::string& path);

}  // namespace troupe::crowd
