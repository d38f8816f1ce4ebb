// CSV export of crowd motion: one row per character per scene frame it is
// in (time_track.h: the frames its time track spans),
//
//   id,frame,time,x,y
//   17,240,8,1.25,-0.5
//
// id = the character's id, frame = the scene frame, time = frame ÷ fps
// (seconds), x, y = where the time track puts it then (metres, between
// path points linearly in time). An unedited character's rows are its path
// points. Numbers are the shortest decimals that read back to the same
// doubles.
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
