// BVH (Biovision Hierarchy) reading and writing.
//
// Reader: any channel order and any subset of the six channels per joint,
// End Sites, LF or CRLF line ends, tabs, scientific notation. A joint's local
// translation is its OFFSET with each animated position channel replacing its
// component (so a root with X/Y/Zposition is placed at the channel values).
// Rotation channels multiply in file order (see motion/euler.h), in degrees.
// Malformed input throws ParseError naming the file, the line and what was
// expected; the Frames: count must match the frame lines exactly.
// Bounds (far beyond real capture, near enough that positions computed from
// them stay finite): joints nest at most kMaxBvhDepth deep, OFFSET and frame
// values are within ±kMaxBvhValue (translations in the file's units,
// rotations in degrees), the frame time is within [kMinBvhFrameTime,
// kMaxBvhFrameTime] seconds.
//
// Writer: the skeleton's own channel layout, rotations decomposed back into
// Euler angles of each joint's channel order (kept continuous from frame to
// frame), numbers printed so that read → write → read reproduces joint
// positions to far better than 1e-4 cm.
#pragma once

#include <string>
#include <string_view>

#include "motion/clip.h"

namespace troupe::motion {

inline constexpr int kMaxBvhDepth = 256;
inline constexpr double kMaxBvhValue = 1e7;
inline constexpr double kMinBvhFrameTime = 1e-6;
inline constexpr double kMaxBvhFrameTime = 60;

// Parses BVH text. `source_name` names the input in error messages.
Clip parse_bvh(std::string_view text, const std::string& source_name);

// Reads and parses a file; a missing or unreadable file is a ParseError with
// line 0.
Clip read_bvh_file(const std::string& path);

std::string write_bvh(const Clip& clip);

// Writes atomically (temporary file, fsync, rename): the target is either
// left as it was or completely replaced.
void write_bvh_file(const Clip& clip, const std::string& path);

}  // namespace troupe::motion
