// BVH export of crowd characters: one file per character, named by its id
// (DIR/17.bvh), written atomically with the motion core's BVH writer
// (motion/bvh.h), so each loads back with read_bvh_file.
#pragma once

#include <string>

#include "motion/clip.h"

namespace troupe::crowd {

// "17.bvh" for id 17.
std::string bvh_file_name(long id);

// Writes `clip` (a character's full-body motion, crowd/full_body.h) to
// `dir`/bvh_file_name(id), creating `dir` if needed; returns the path.
// Throws base::Error when the folder cannot be made or the file written
// (an existing file is then left as it was).
std::string save_character_bvh(const motion::Clip& clip, long id, const std::string& dir);

}  // namespace troupe::crowd
