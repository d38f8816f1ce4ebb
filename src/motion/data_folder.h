// Finding the data folder: --data DIR, else $TROUPE_DATA, else ../shared/data
// beside the project (the source tree this binary was built from), else
// ../shared/data and shared/data relative to the working directory.
#pragma once

#include <string>
#include <vector>

namespace troupe::motion {

struct DataFolder {
  std::string path;    // the folder found
  std::string source;  // how it was found: "--data", "TROUPE_DATA", "project default", "working directory"
};

// `flag` is the --data value ("" when not given). Throws Error listing every
// place looked at and how to supply a folder when none exists. A --data or
// TROUPE_DATA value that does not exist is an error (no silent fallback).
DataFolder locate_data_folder(const std::string& flag);

// The candidates locate_data_folder tries after --data and TROUPE_DATA.
std::vector<std::string> default_data_folders();

}  // namespace troupe::motion
