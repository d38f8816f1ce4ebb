// What a VMC tracker sender says, read from decoded OSC messages
// (osc_packet.h). Every tracker message carries a name and a pose in
// Unity's frame (unity_frame.h):
//
//   /VMC/Ext/Tra/Pos  s serial, f px py pz, f qx qy qz qw   a tracker (Vive, Tundra, SlimeVR…)
//   /VMC/Ext/Hmd/Pos  the same for a head-mounted display
//   /VMC/Ext/Con/Pos  the same for a hand controller
//   /troupe/sensor    s name, f px py pz, f qx qy qz qw     a sensor of the database's layout, by name
//   /troupe/calibrate (no arguments)                         take the calibration pose now
//
// Numbers may be sent as f, d or i. Other VMC addresses (/VMC/Ext/OK,
// /VMC/Ext/T, /VMC/Ext/Bone/Pos …) are known and ignored; anything else is
// unknown. A message at a tracker address with the wrong arguments, or a
// pose that is not finite or whose quaternion is far from unit length, is
// malformed, with a line saying what was expected.
#pragma once

#include <string>

#include "live/osc_packet.h"
#include "live/unity_frame.h"

namespace troupe::live {

enum class TrackerSource { tracker, hmd, controller, sensor };

enum class VmcInputKind {
  tracker,    // `tracker` holds the reading
  calibrate,  // a request to calibrate now
  ignored,    // a known VMC message troupe has no use for
  unknown,    // an address troupe does not know
  malformed,  // `problem` says what was expected
};

struct TrackerReading {
  TrackerSource source = TrackerSource::tracker;
  std::string name;  // the tracker's serial, or the layout's sensor name for /troupe/sensor
  UnityPose pose;    // quaternion normalised
};

struct VmcInput {
  VmcInputKind kind = VmcInputKind::unknown;
  TrackerReading tracker;
  std::string problem;
};

// Reads one message. Never throws.
VmcInput read_vmc_input(const OscMessage& message);

// The addresses, for senders (perf send) and the tests.
inline constexpr const char* kVmcTrackerAddress = "/VMC/Ext/Tra/Pos";
inline constexpr const char* kVmcHmdAddress = "/VMC/Ext/Hmd/Pos";
inline constexpr const char* kVmcControllerAddress = "/VMC/Ext/Con/Pos";
inline constexpr const char* kTroupeSensorAddress = "/troupe/sensor";
inline constexpr const char* kTroupeCalibrateAddress = "/troupe/calibrate";

// A tracker reading as the message that read_vmc_input reads back (floats).
OscMessage tracker_message(const TrackerReading& reading);

}  // namespace troupe::live
