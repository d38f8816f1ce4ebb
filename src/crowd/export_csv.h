// CSV export of crowd motion paths: one row per path point,
//
//   id,frame,time,x,y
//   17,240,8,1.25,-0.5
//
// id = the character's id, frame = its start_frame + the point's index
// (scene frames), time = the point's time-track value (seconds), x, y =
// the path point (metres). Numbers are the shortest decimals that read back
// to the same doubles.
#pragma once

#include <string>
#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// The CSV text (header line included) of the given characters (indices
// into scene.characters, in that order; all of them when empty). Throws
// base::Error for an index that names no character.
std::string paths_csv(const Scene& scene, const std::vector<int>& characters = {});

// Writes paths_csv atomically to `path`.
void save_paths_csv(const Scene& scene, const std::string& path, const std::vector<int>& characters = {});

}  // namespace troupe::crowd
