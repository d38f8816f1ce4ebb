// Foot contacts and foot-sliding cleanup of a re-placed crowd character
// (docs/crowd.md, "Full body and export"; thesis §4.4.1: "the character's motion along
// the deformed path requires a final touch-up to avoid foot-sliding
// artifacts. We use inverse kinematics to enforce the foot constraints").
//
// Contacts are detected in the motion itself (world space, cm, Y up): a
// frame is a contact of a foot when its ankle (the Foot joint) is low — at
// most `height_tolerance_cm` above the lowest height that ankle reaches in
// the clip — and slow — its horizontal speed at most
// `speed_tolerance_cm_s` + `body_speed_fraction` × the pelvis's horizontal
// speed. Runs of at least `min_frames` such frames are the contacts.
//
// Cleanup: each contact's ankle is pinned on the ground plane at its mean
// horizontal (X, Z) position over the contact (its height stays the
// animated one, so the heel still rolls), and the leg upper → mid → foot is
// re-solved with two-bone IK (motion/limb_ik.h); the foot keeps its
// animated global rotation. The pin is blended in and out over
// `blend_frames` frames on either side with a smoothstep weight.
//
// Foot sliding measure: the mean horizontal ankle speed over the steps
// between consecutive frames of a contact (cm/s), both feet pooled.
#pragma once

#include <vector>

#include "motion/clip.h"
#include "motion/skeleton.h"
#include "motion/vec.h"

namespace troupe::crowd {

// One leg: hip → knee → ankle, and the toe below the ankle (or −1).
struct Leg {
  int upper = -1, mid = -1, foot = -1, toe = -1;
  bool found() const { return upper >= 0 && mid >= 0 && foot >= 0; }
};

struct Legs {
  Leg left, right;
  bool found() const { return left.found() && right.found(); }
};

// The legs by the ankle joint's name: Foot_L / Foot_R (the shared mocap),
// LeftFoot / RightFoot, l_foot / r_foot, LeftAnkle / RightAnkle; the knee
// and hip are the ankle's parent and grandparent, the toe its first child.
// Legs that are not found are left at −1.
Legs find_legs(const motion::Skeleton& skeleton);

struct FootContactOptions {
  double height_tolerance_cm = 5;     // ankle height above its lowest, cm
  double speed_tolerance_cm_s = 20;   // horizontal ankle speed allowed at rest, cm/s
  double body_speed_fraction = 0.25;  // plus this fraction of the pelvis's horizontal speed
  int min_frames = 3;                 // shortest contact, frames
  int blend_frames = 4;               // ease in / out of a pin, frames on each side
};

// A contact of one foot: frames [first, last] of the clip, and the pin: the
// ankle's mean world position over the contact (cm; the cleanup uses its
// X and Z).
struct FootContact {
  int side = 0;  // 0 left, 1 right
  int first = 0, last = 0;
  motion::Vec3 pin;
};

// The contacts of both feet, left ones first, each in frame order; none
// when the legs are not found or the clip has fewer than 2 frames.
std::vector<FootContact> detect_foot_contacts(const motion::Clip& clip, const Legs& legs,
                                              const FootContactOptions& options = {});

struct FootSliding {
  double mean_speed_cm_s = 0;  // mean horizontal ankle speed during contacts, cm/s (0 without contacts)
  long steps = 0;              // frame-to-frame steps it averages
};

// The sliding measure of `clip` over the given contacts (their frames, not
// their pins).
FootSliding foot_sliding(const motion::Clip& clip, const Legs& legs, const std::vector<FootContact>& contacts);

struct FootCleanupReport {
  bool legs_found = false;
  int contacts = 0;
  long contact_frames = 0;
  FootSliding before, after;
  double max_pin_error_cm = 0;  // worst |ankle − pin| (horizontal) on a contact frame after the IK, cm
};

// Detects the contacts of `clip`, pins them and re-solves the legs, in
// place. A clip without recognisable legs is left as it is
// (legs_found = false).
FootCleanupReport clean_foot_sliding(motion::Clip& clip, const FootContactOptions& options = {});

}  // namespace troupe::crowd
