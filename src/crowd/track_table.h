// The observations of a trajectory file as its reader gives them, in file
// order, before they are resampled into a scene (crowd/import.h).
//
// A file stamps its observations either with frame numbers (obsmat, frame
// id x y text, CSV with a frame column: seconds = frame ÷ the source rate)
// or with times in seconds (CSV with a time column). Positions are metres
// on the ground, or image pixels until a homography maps them
// (crowd/homography.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace troupe::crowd {

// One observation stamped with a frame number.
struct TrackPoint {
  long id = 0;          // pedestrian id
  long frame = 0;       // frame number, at the file's source rate
  double x = 0, y = 0;  // position: metres (pixels before a homography)
  long line = 0;        // the file's line it was read from (1-based; 0: not read from a file)
};

// One observation stamped with a time in seconds.
struct TimedPoint {
  long id = 0;          // pedestrian id
  double t = 0;         // seconds
  double x = 0, y = 0;  // position: metres (pixels before a homography)
  long line = 0;        // the file's line it was read from (1-based; 0: not read from a file)
};

struct TrackTable {
  std::vector<TrackPoint> frames;  // observations stamped with frame numbers, or
  std::vector<TimedPoint> timed;   // with seconds; one of the two is empty
  std::string columns;             // the header's columns used, "id,time,x,y" in that role order ("" : no header)
  bool empty() const { return frames.empty() && timed.empty(); }
  std::size_t size() const { return frames.size() + timed.size(); }
};

}  // namespace troupe::crowd
