#include "motion/data_folder.h"

#include <cstdlib>
#include <filesystem>

#include "base/error.h"

#ifndef TROUPE_DEFAULT_DATA_DIR
#define TROUPE_DEFAULT_DATA_DIR "../shared/data"
#endif

namespace troupe::motion {

namespace fs = std::filesystem;

namespace {
bool is_dir(const std::string& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}
std::string clean(const std::string& p) {
  std::error_code ec;
  const auto c = fs::weakly_canonical(p, ec);
  return ec ? p : c.string();
}
}  // namespace

std::vector<std::string> default_data_folders() { return {TROUPE_DEFAULT_DATA_DIR, "../shared/data", "shared/data"}; }

DataFolder locate_data_folder(const std::string& flag) {
  if (!flag.empty()) {
    if (!is_dir(flag)) throw base::Error("data folder given by --data does not exist or is not a folder: " + flag);
    return {clean(flag), "--data"};
  }
  if (const char* env = std::getenv("TROUPE_DATA"); env != nullptr && *env != '\0') {
    if (!is_dir(env))
      throw base::Error(std::string("data folder given by TROUPE_DATA does not exist or is not a folder: ") + env);
    return {clean(env), "TROUPE_DATA"};
  }
  const auto candidates = default_data_folders();
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (is_dir(candidates[i])) return {clean(candidates[i]), i == 0 ? "project default" : "working directory"};
  std::string msg = "no data folder found. Looked for:\n  --data DIR (not given)\n  $TROUPE_DATA (not set)\n";
  for (const auto& c : candidates) msg += "  " + c + " (not found)\n";
  msg += "Give one with --data DIR or TROUPE_DATA=DIR; it should contain mocap/ (BVH) and crowd/ (trajectories).";
  throw base::Error(msg);
}

}  // namespace troupe::motion
