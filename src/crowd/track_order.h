// The order of the time tracks (thesis §4.3.1): the rows of the
// time-track plane, sorted by a key or rearranged by hand. Scene::track_order
// holds the order (character indices, row by row; empty = by index), and
// time cages read a character's row from it (Scene::track_row).
#pragma once

#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// What sorted_track_order sorts by, ascending; ties keep character index
// order, so the result is deterministic.
enum class TrackSort {
  index,   // the character's index in the scene (the default order)
  id,      // Character::id
  x,       // the mean x of the motion path (metres)
  y,       // the mean y of the motion path (metres)
  axis,    // the mean of the path's projection on `axis` (need not be unit)
  timing,  // the reference time of the first path point (when the action starts), then start_frame
  end,     // the reference time of the last path point (when the action ends)
};

// The row order for `by`: a permutation of the character indices, row
// 0 first. Throws base::Error for a zero or non-finite axis (TrackSort::axis)
// or a character without path points.
std::vector<int> sorted_track_order(const Scene& scene, TrackSort by, Vec2 axis = {1, 0});

// Sorts the scene's tracks: scene.track_order = sorted_track_order(…).
void sort_tracks(Scene& scene, TrackSort by, Vec2 axis = {1, 0});

// Moves character `character`'s track to row `new_row` (0 ≤ new_row <
// #characters), the tracks in between shifting by one row (drag and drop of
// a row). Throws base::Error for a character or row out of range or a
// track order that is not a permutation (the scene is then unchanged).
// Time cages already in scene.cages keep their polygons, so they may then
// enclose other tracks.
void move_track(Scene& scene, int character, int new_row);

// The scene's order as an explicit permutation (identity when
// track_order is empty). Throws base::Error when it is not a
// permutation of the characters.
std::vector<int> track_order_of(const Scene& scene);

}  // namespace troupe::crowd
