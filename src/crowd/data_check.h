// Scanning a data folder (`troupe data check`): every BVH file parsed (and
// optionally written and read back), every trajectory file (obsmat.txt) and
// group file (groups.txt) parsed, group ids checked against their
// trajectories. Here because it reads both motion capture (motion) and
// trajectories (crowd/obsmat.h), and crowd is the lowest module that may read
// both. A file its reader refuses is a failure in the report, not an
// exception.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace troupe::crowd {

struct DataFailure {
  std::string file;    // relative to the data folder
  std::string reason;  // the reader's message
};

struct DataCheckReport {
  std::string folder;
  int bvh_files = 0;
  long long frames = 0;  // BVH frames in all files that parsed
  double seconds_of_motion = 0;
  int trajectory_files = 0;
  long long observations = 0;
  long long pedestrians = 0;  // distinct ids summed over trajectory files
  int group_files = 0;
  long long groups = 0;
  int round_tripped = 0;
  double max_round_trip_error = 0;  // data units
  std::vector<DataFailure> failures;
  double seconds = 0;  // wall time of the check
};

struct DataCheckOptions {
  bool round_trip = false;  // also write every BVH to memory, read it back and compare FK
  // Called after each file with (files done, files total, current file).
  std::function<void(int, int, const std::string&)> progress;
};

DataCheckReport check_data_folder(const std::string& folder, const DataCheckOptions& options);

}  // namespace troupe::crowd
