#include "crowd/export_bvh.h"

#include <filesystem>

#include "base/error.h"
#include "motion/bvh.h"

namespace troupe::crowd {

namespace fs = std::filesystem;

std::string bvh_file_name(long id) { return std::to_string(id) + ".bvh"; }

std::string save_character_bvh(const motion::Clip& clip, long id, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw base::Error("cannot make the BVH folder " + dir + (ec ? ": " + ec.message() : ""));
  const std::string path = (fs::path(dir) / bvh_file_name(id)).string();
  motion::write_bvh_file(clip, path);
  return path;
}

}  // namespace troupe::crowd
