// VMC tracker input and Unity's frame: each address read as what it is,
// wrong arguments named, conversions exact both ways on known poses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "base/math.h"
#include "live/osc_encode.h"
#include "live/osc_packet.h"
#include "live/unity_frame.h"
#include "live/vmc_input.h"
#include "motion/quat.h"

using namespace troupe;
using live::OscArgument;
using live::OscMessage;
using live::VmcInputKind;

namespace {

OscMessage tracker(const std::string& address, const std::string& name, double px, double py, double pz, double qx,
                   double qy, double qz, double qw) {
  const auto f = [](double v) { return OscArgument{'f', v, {}}; };
  return {address, {{'s', 0, name}, f(px), f(py), f(pz), f(qx), f(qy), f(qz), f(qw)}};
}

// Through the wire and back, as perf live sees it.
live::VmcInput over_the_wire(const OscMessage& m) {
  std::vector<OscMessage> out;
  EXPECT_TRUE(live::decode_osc_packet(live::encode_osc_message(m), out));
  EXPECT_EQ(out.size(), 1u);
  return out.empty() ? live::VmcInput{} : live::read_vmc_input(out[0]);
}

}  // namespace

TEST(VmcInput, TrackerHmdControllerAndSensorMessages) {
  const double s = std::sqrt(0.5);
  const auto t = over_the_wire(tracker("/VMC/Ext/Tra/Pos", "LHR-1A2B", 0.5, 1.25, -0.25, 0, s, 0, s));
  ASSERT_EQ(t.kind, VmcInputKind::tracker) << t.problem;
  EXPECT_EQ(t.tracker.source, live::TrackerSource::tracker);
  EXPECT_EQ(t.tracker.name, "LHR-1A2B");
  EXPECT_EQ(t.tracker.pose.position_m.x, 0.5);
  EXPECT_EQ(t.tracker.pose.position_m.y, 1.25);
  EXPECT_EQ(t.tracker.pose.position_m.z, -0.25);
  EXPECT_NEAR(t.tracker.pose.rotation.w, s, 1e-7);  // VMC sends x, y, z, w
  EXPECT_NEAR(t.tracker.pose.rotation.y, s, 1e-7);
  EXPECT_EQ(over_the_wire(tracker("/VMC/Ext/Hmd/Pos", "HMD", 0, 1.6, 0, 0, 0, 0, 1)).tracker.source,
            live::TrackerSource::hmd);
  EXPECT_EQ(over_the_wire(tracker("/VMC/Ext/Con/Pos", "L", 0, 1, 0, 0, 0, 0, 1)).tracker.source,
            live::TrackerSource::controller);
  const auto n = over_the_wire(tracker("/troupe/sensor", "hand_l", 0, 1, 0, 0, 0, 0, 1));
  EXPECT_EQ(n.tracker.source, live::TrackerSource::sensor);
  EXPECT_EQ(n.tracker.name, "hand_l");
  // Numbers as doubles or integers are numbers too; the quaternion is normalised.
  OscMessage d = tracker("/troupe/sensor", "pelvis", 0, 1, 0, 0, 0, 0, 1);
  for (std::size_t k = 1; k < 8; ++k) d.arguments[k].type = k % 2 ? 'd' : 'i';
  d.arguments[7] = {'d', 1.05, {}};
  const auto dd = over_the_wire(d);
  ASSERT_EQ(dd.kind, VmcInputKind::tracker) << dd.problem;
  EXPECT_DOUBLE_EQ(dd.tracker.pose.rotation.w, 1.0);
}

TEST(VmcInput, CalibrateKnownIgnoredAndUnknownAddresses) {
  EXPECT_EQ(over_the_wire({"/troupe/calibrate", {}}).kind, VmcInputKind::calibrate);
  EXPECT_EQ(over_the_wire({"/VMC/Ext/OK", {{'i', 1, {}}}}).kind, VmcInputKind::ignored);
  EXPECT_EQ(over_the_wire({"/VMC/Ext/T", {{'f', 3.5, {}}}}).kind, VmcInputKind::ignored);
  EXPECT_EQ(over_the_wire({"/VMC/Ext/Bone/Pos", {{'s', 0, "Hips"}}}).kind, VmcInputKind::ignored);
  EXPECT_EQ(over_the_wire({"/avatar/parameters/x", {{'f', 1, {}}}}).kind, VmcInputKind::unknown);
}

TEST(VmcInput, WrongArgumentsAreMalformedWithWhatWasExpected) {
  const auto problem = [](const OscMessage& m) {
    const auto in = live::read_vmc_input(m);
    EXPECT_EQ(in.kind, VmcInputKind::malformed) << m.address;
    return in.problem;
  };
  OscMessage short_one = tracker("/VMC/Ext/Tra/Pos", "T", 0, 1, 0, 0, 0, 0, 1);
  short_one.arguments.pop_back();
  EXPECT_EQ(problem(short_one), "/VMC/Ext/Tra/Pos: expected a name and 7 numbers (px py pz qx qy qz qw)");
  OscMessage no_name = tracker("/VMC/Ext/Tra/Pos", "T", 0, 1, 0, 0, 0, 0, 1);
  no_name.arguments[0] = {'f', 2, {}};
  EXPECT_EQ(problem(no_name), "/VMC/Ext/Tra/Pos: expected a name and 7 numbers (px py pz qx qy qz qw)");
  OscMessage text_number = tracker("/troupe/sensor", "T", 0, 1, 0, 0, 0, 0, 1);
  text_number.arguments[3] = {'s', 0, "1.0"};
  EXPECT_EQ(problem(text_number), "/troupe/sensor: argument 4 is not a finite number");
  EXPECT_EQ(problem(tracker("/VMC/Ext/Hmd/Pos", "H", std::nan(""), 1, 0, 0, 0, 0, 1)),
            "/VMC/Ext/Hmd/Pos: argument 2 is not a finite number");
  EXPECT_EQ(problem(tracker("/VMC/Ext/Con/Pos", "C", 0, std::numeric_limits<double>::infinity(), 0, 0, 0, 0, 1)),
            "/VMC/Ext/Con/Pos: argument 3 is not a finite number");
  EXPECT_NE(problem(tracker("/VMC/Ext/Tra/Pos", "T", 0, 1, 0, 0, 0, 0, 0)).find("not a unit quaternion"),
            std::string::npos);
  EXPECT_NE(problem(tracker("/VMC/Ext/Tra/Pos", "", 0, 1, 0, 0, 0, 0, 1)).find("expected a name of 1 to 256 bytes"),
            std::string::npos);
  EXPECT_NE(problem(tracker("/VMC/Ext/Tra/Pos", std::string(300, 'x'), 0, 1, 0, 0, 0, 0, 1)).find("1 to 256"),
            std::string::npos);
}

TEST(VmcInput, TrackerMessageReadsBackAsTheReading) {
  live::TrackerReading r;
  r.source = live::TrackerSource::controller;
  r.name = "CTRL-R";
  r.pose = {{0.25, 1.0, -0.5}, motion::normalized(motion::Quat{0.9, 0.1, -0.3, 0.2})};
  const auto back = over_the_wire(live::tracker_message(r));
  ASSERT_EQ(back.kind, VmcInputKind::tracker) << back.problem;
  EXPECT_EQ(back.tracker.source, r.source);
  EXPECT_EQ(back.tracker.name, r.name);
  EXPECT_NEAR(back.tracker.pose.position_m.z, -0.5, 1e-7);
  EXPECT_LT(motion::geodesic_angle(back.tracker.pose.rotation, r.pose.rotation), 1e-6);
}

TEST(UnityFrame, KnownPosesConvertBothWays) {
  constexpr double kCm = 100;
  // A point to Unity's right (+X), up and forward: our −X, in centimetres.
  const motion::Transform t = live::from_unity({{0.3, 1.5, 0.2}, motion::Quat::identity()}, kCm);
  EXPECT_NEAR(t.translation.x, -30, 1e-12);
  EXPECT_NEAR(t.translation.y, 150, 1e-12);
  EXPECT_NEAR(t.translation.z, 20, 1e-12);
  // Unity's +90° about Y turns +Z (forward) to +X (its right); here the same
  // turn takes +Z to −X (our right): −90° about Y.
  const motion::Quat yaw_u = motion::quat_from_axis_angle({0, 1, 0}, base::kPi / 2);
  const motion::Transform turned = live::from_unity({{0, 0, 0}, yaw_u}, kCm);
  const motion::Vec3 fwd = motion::rotate(turned.rotation, {0, 0, 1});
  EXPECT_NEAR(fwd.x, -1, 1e-12);
  EXPECT_NEAR(fwd.z, 0, 1e-12);
  // A rotation about the mirrored axis (X) keeps its sign: pitch is pitch.
  const motion::Quat pitch_u = motion::quat_from_axis_angle({1, 0, 0}, 0.4);
  EXPECT_LT(motion::geodesic_angle(live::from_unity({{}, pitch_u}, kCm).rotation, pitch_u), 1e-12);
  // Conversions commute with rotating a point: mirror(R p) = R' mirror(p).
  const motion::Quat q = motion::normalized(motion::Quat{0.7, 0.2, -0.5, 0.4});
  const motion::Vec3 p{0.3, -0.2, 0.9};
  const motion::Vec3 rp = motion::rotate(q, p);
  const motion::Transform a = live::from_unity({rp, motion::Quat::identity()}, 1);
  const motion::Transform b = live::from_unity({p, q}, 1);
  const motion::Vec3 rb = motion::rotate(b.rotation, b.translation);
  EXPECT_NEAR(a.translation.x, rb.x, 1e-12);
  EXPECT_NEAR(a.translation.y, rb.y, 1e-12);
  EXPECT_NEAR(a.translation.z, rb.z, 1e-12);
  // And back, exactly.
  const live::UnityPose u = live::to_unity(b, 1);
  EXPECT_NEAR(u.position_m.x, p.x, 1e-15);
  EXPECT_NEAR(u.rotation.y, q.y, 1e-15);
  const live::UnityPose m = live::to_unity(t, kCm);
  EXPECT_NEAR(m.position_m.x, 0.3, 1e-12);
  EXPECT_NEAR(m.position_m.y, 1.5, 1e-12);
}
