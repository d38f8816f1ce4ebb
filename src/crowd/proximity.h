// Contacts: pairs of characters whose simultaneous positions come closer
// than a radius (the collisions that `troupe crowd render --collisions`
// marks and a generated crossing scene is made to have).
//
// Simultaneous means the same scene frame: character c's path point k is
// at frame start_frame + k. Each frame's positions are put in a uniform grid
// of cells `radius` wide, so only neighbouring cells are compared:
// O(path points · log) for a scene without crowding: 55–130 ms for the 600
// characters (230,600 path points) of thesis table 4.2 (d) on a 2-core
// machine, 5–20 ms for the 100 of the crossing.
#pragma once

#include <cstddef>
#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// One contact: characters a < b (indices into Scene::characters) closer than
// the radius in every scene frame first_frame..last_frame (consecutive
// frames; a pair that parts and meets again has one contact per meeting).
struct Contact {
  int a = 0, b = 0;
  int first_frame = 0, last_frame = 0;  // scene frames
  int closest_frame = 0;                // the frame of the smallest distance (the first such)
  double distance = 0;                  // metres, at closest_frame (< radius)
  Vec2 midpoint;                        // of the two positions at closest_frame, metres
  friend bool operator==(const Contact&, const Contact&) = default;
};

// Every contact closer than `radius` metres (distance < radius), ordered by
// first_frame, then a, then b. Validates the scene first (throws SceneError)
// and throws base::Error when the radius is not positive and finite.
std::vector<Contact> find_contacts(const Scene& scene, double radius);

// How many different pairs of characters the contacts name.
std::size_t colliding_pairs(const std::vector<Contact>& contacts);

}  // namespace troupe::crowd
