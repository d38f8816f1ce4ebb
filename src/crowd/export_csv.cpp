#include "crowd/export_csv.h"

#include <array>
#include <charconv>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/time_track.h"

namespace troupe::crowd {

namespace {

// Shortest decimal that reads back to the same double.
void append_number(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

void append_number(std::string& out, long v) {
  std::array<char, 24> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

}  // namespace

std::string paths_csv(const Scene& scene, const std::vector<int>& characters) {
  std::vector<int> which = characters;
  if (which.empty())
    for (int c = 0; c < static_cast<int>(scene.characters.size()); ++c) which.push_back(c);
  std::string out = "id,frame,time,x,y\n";
  for (const int c : which) {
    if (c < 0 || c >= static_cast<int>(scene.characters.size()))
      throw base::Error("character index " + std::to_string(c) + " names no character (the scene has " +
                        std::to_string(scene.characters.size()) + ")");
    const Character& ch = scene.characters[static_cast<std::size_t>(c)];
    const FrameSpan span = scene_frames(ch, scene.fps);
    for (int f = span.first; f <= span.last; ++f) {
      Vec2 p;
      if (!position_at_frame(ch, f, scene.fps, p)) continue;
      append_number(out, ch.id);
      out += ',';
      append_number(out, static_cast<long>(f));
      out += ',';
      append_number(out, static_cast<double>(f) / scene.fps);
      out += ',';
      append_number(out, p.x);
      out += ',';
      append_number(out, p.y);
      out += '\n';
    }
  }
  return out;
}

void save_paths_csv(const Scene& scene, const std::string& path, const std::vector<int>& characters) {
  base::write_file_atomic(path, paths_csv(scene, characters));
}

}  // namespace troupe::crowd
