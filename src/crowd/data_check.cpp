#include "crowd/data_check.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>

#include "base/clock.h"
#include "base/error.h"
#include "crowd/obsmat.h"
#include "motion/bvh.h"
#include "motion/fk.h"

namespace troupe::crowd {

namespace fs = std::filesystem;

namespace {

enum class Kind { bvh, obsmat, groups };

double round_trip_error(const motion::Clip& clip, const std::string& name) {
  const motion::Clip back = motion::parse_bvh(motion::write_bvh(clip), name + " (written back)");
  if (back.frame_count() != clip.frame_count() || back.joint_count() != clip.joint_count())
    throw base::Error("round trip changed the frame or joint count");
  return motion::max_joint_distance(clip, back);
}

// The first id of any group that is not among `known`, or −1.
long first_unknown_id(const std::vector<Group>& groups, const std::set<long>& known) {
  for (const auto& g : groups)
    for (long id : g)
      if (!known.count(id)) return id;
  return -1;
}

}  // namespace

DataCheckReport check_data_folder(const std::string& folder, const DataCheckOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  DataCheckReport r;
  r.folder = folder;

  std::vector<std::pair<std::string, Kind>> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string name = it->path().filename().string();
    std::string ext = it->path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".bvh")
      files.emplace_back(it->path().string(), Kind::bvh);
    else if (name == "obsmat.txt")
      files.emplace_back(it->path().string(), Kind::obsmat);
    else if (name == "groups.txt")
      files.emplace_back(it->path().string(), Kind::groups);
  }
  if (ec) r.failures.push_back({folder, "cannot list folder: " + ec.message()});
  std::sort(files.begin(), files.end());

  // Pedestrian ids per folder, to check group files against.
  std::map<std::string, std::set<long>> ids_by_dir;
  for (const auto& [path, kind] : files) {
    if (kind != Kind::obsmat) continue;
    ++r.trajectory_files;
    const std::string rel = fs::relative(path, folder).string();
    try {
      const auto obs = read_obsmat_file(path);
      std::set<long>& ids = ids_by_dir[fs::path(path).parent_path().string()];
      for (const auto& o : obs) ids.insert(o.id);
      r.observations += static_cast<long long>(obs.size());
      r.pedestrians += static_cast<long long>(ids.size());
    } catch (const base::Error& e) {
      r.failures.push_back({rel, e.what()});
    }
  }

  const int total = static_cast<int>(files.size());
  int done = 0;
  for (const auto& [path, kind] : files) {
    const std::string rel = fs::relative(path, folder).string();
    try {
      if (kind == Kind::bvh) {
        ++r.bvh_files;
        const motion::Clip clip = motion::read_bvh_file(path);
        r.frames += clip.frame_count();
        r.seconds_of_motion += clip.frame_count() * clip.frame_time;
        if (options.round_trip) {
          const double err = round_trip_error(clip, path);
          r.max_round_trip_error = std::max(r.max_round_trip_error, err);
          ++r.round_tripped;
          if (!(err <= 1e-4))
            r.failures.push_back({rel, "round trip moved a joint by " + std::to_string(err) + " (limit 1e-4)"});
        }
      } else if (kind == Kind::groups) {
        ++r.group_files;
        const auto groups = read_groups_file(path);
        r.groups += static_cast<long long>(groups.size());
        const auto it = ids_by_dir.find(fs::path(path).parent_path().string());
        if (it == ids_by_dir.end()) {
          r.failures.push_back({rel, "no obsmat.txt beside this groups file to take pedestrian ids from"});
        } else {
          if (const long id = first_unknown_id(groups, it->second); id >= 0)
            r.failures.push_back({rel, "group names pedestrian id " + std::to_string(id) +
                                           ", which obsmat.txt beside it does not have"});
        }
      }
    } catch (const base::Error& e) {
      r.failures.push_back({rel, e.what()});
    }
    ++done;
    if (options.progress) options.progress(done, total, rel);
  }
  r.seconds = base::seconds_since(t0);
  return r;
}

}  // namespace troupe::crowd
