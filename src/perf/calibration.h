// T-pose calibration (thesis eq. 3.1): p̃ = T_p·p + b, q̃ = T_q·q per sensor.
//
// The performer holds the calibration pose for a moment. From those frames
// calibrate() finds
//   - the room → character mapping shared by all sensors: a uniform scale s
//     (performer size), a heading θ about the vertical (trackers know which
//     way is up) and a translation t, by a least-squares similarity fit of
//     the sensor positions to the calibration pose's joint positions (any
//     subset of sensors: with one sensor s = 1; when the sensors spread too
//     little horizontally for the fit to tell the heading well, e.g. the
//     pelvis and the ankles, θ is the mean yaw of their orientations, each
//     assumed mounted as the layout says);
//   - per sensor, the mounting: the sensor's rotation relative to its joint
//     and its position in the joint's frame.
// apply_calibration() then maps every reading to the character-space global
// transform of the joint it rides on:
//   p_char = R_θ⁻¹(p − t)/s,  q_joint = R_θ⁻¹·q·M⁻¹,  p_joint = p_char − q_joint·m.
// (So T_p = R_θ⁻¹/s and b = −T_p·t − q_joint·m, T_q = R_θ⁻¹·(·)·M⁻¹ in eq. 3.1.)
//
// One still pose cannot tell a sensor strapped a little off its joint from
// an error of the body's fit: the fit takes the mean of the offsets for a
// shift of the body (about 1 cm with five sensors 2 cm off), which shows
// once the limbs turn. calibrate_with_mounting() adds a second hold, the
// mounting pose (t_pose.h: the arms lowered, the legs turned toes out), in
// which each limb sensor has turned relative to the others: the offsets and
// the fit are then one linear least-squares problem for a given heading,
// and the heading the one that leaves the least (a golden-section search
// within 20° of the T-pose's), as a tracker's "mounting calibration" does.
#pragma once

#include <span>
#include <vector>

#include "motion/vec.h"
#include "perf/sensor_stream.h"

namespace troupe::perf {

struct Calibration {
  double scale = 1;                          // room units per character unit
  motion::Quat heading;                      // character space → room, about +Y
  motion::Vec3 translation;                  // room position of the character-space origin, data units
  std::vector<motion::Quat> mount_rotation;  // #n: sensor frame relative to its joint's frame
  std::vector<motion::Vec3> mount_offset;    // #n: sensor position in its joint's frame, character units
  // #n: position misfit of the similarity at the calibration pose (with a
  // mounting hold: of the whole fit, RMS over the two holds), data units.
  std::vector<double> residual;
  bool mounting = false;  // the offsets come from a mounting hold too (calibrate_with_mounting)
  // The trackers' noise as the hold shows it: per sensor the RMS deviation
  // of its readings from their mean, per axis (positions, cm) and per
  // rotation axis (orientations, degrees); the median over the sensors. A
  // performer who sways during the hold raises it. −1 when the hold has
  // fewer than 5 frames (then nothing is measured).
  double position_noise_cm = -1;
  double orientation_noise_deg = -1;
};

// `targets` are the #n character-space global transforms of the sensor joints
// in the calibration pose; frames [first, first + count) of the stream hold
// that pose. Throws base::Error when the range is outside the stream, a
// sensor is invalid in every frame of it, or the sensor count differs.
// units_per_metre: the data's units (100: centimetres; the database's
// units_per_metre()), for the spread the heading needs from positions.
Calibration calibrate(const SensorStream& stream, int first, int count, const std::vector<motion::Transform>& targets,
                      double units_per_metre);

// A still hold: frames [first, first + count) of a stream, in which the
// performer holds a pose whose sensor joints are at `targets` (#n
// character-space global transforms).
struct CalibrationHold {
  int first = 0, count = 0;
  std::vector<motion::Transform> targets;
};

// The T-pose hold and then the mounting hold. Throws base::Error as
// calibrate() does for either hold, when the two do not tell the offsets
// apart (no sensor turned between them), or when the mounting hold does not
// fit the mounting pose (the performer held another pose: a sensor's
// position misfit above kMaxMountingMisfitCm, or its orientation turned
// more than kMaxMountingTurnDeg from what the T-pose's mounting and the
// mounting pose give, as toes turned out 10° instead of 30° would be).
// Heading noise as calibrate(): from the T-pose.
inline constexpr double kMaxMountingMisfitCm = 5;
inline constexpr double kMaxMountingTurnDeg = 10;
Calibration calibrate_with_mounting(const SensorStream& stream, const CalibrationHold& t_pose,
                                    const CalibrationHold& mounting, double units_per_metre);

// One frame of readings (#n) → character-space joint transforms (#n).
// Invalid samples stay invalid (their values are not touched). Returns false
// (writing nothing) when `in`, `out` and the calibration differ in #n.
bool apply_calibration(const Calibration& calibration, std::span<const SensorSample> in, std::span<SensorSample> out);

}  // namespace troupe::perf
