// BVH reading of every channel order and subset, and exact write → read
// round trips, on small hand-written files.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "base/error.h"
#include "motion/bvh.h"
#include "motion/euler.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "test_support.h"

using namespace troupe::motion;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

std::string axis_channels(const RotationOrder& o) {
  std::string s;
  for (Axis a : o) s += std::string(" ") + "XYZ"[static_cast<int>(a)] + "rotation";
  return s;
}

double max_position_difference(const Clip& a, const Clip& b) {
  EXPECT_EQ(a.frame_count(), b.frame_count());
  return max_joint_distance(a, b);
}

}  // namespace

TEST(BvhChannels, EveryRotationOrderMultipliesInFileOrder) {
  for (const auto& o : all_rotation_orders()) {
    const std::string text =
        "HIERARCHY\nROOT r\n{\n  OFFSET 0 0 0\n  CHANNELS 3" + axis_channels(o) +
        "\n  JOINT c\n  {\n    OFFSET 1 2 3\n    CHANNELS 3" + axis_channels(o) +
        "\n    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n"
        "10 -20 30 -40 50 60\n";
    const Clip c = parse_bvh(text, "orders.bvh");
    ASSERT_EQ(c.frame_count(), 1);
    const Quat expected_root = euler_to_quat(Vec3{10 * kDeg, -20 * kDeg, 30 * kDeg}, o);
    const Quat expected_child = euler_to_quat(Vec3{-40 * kDeg, 50 * kDeg, 60 * kDeg}, o);
    EXPECT_NEAR(geodesic_angle(c.rotation(0, 0), expected_root), 0, 1e-12) << rotation_order_name(o);
    EXPECT_NEAR(geodesic_angle(c.rotation(0, 1), expected_child), 0, 1e-12) << rotation_order_name(o);
    // The child's translation is its offset (no position channels).
    EXPECT_DOUBLE_EQ(c.translation(0, 1).z, 3);
    EXPECT_DOUBLE_EQ(c.frame_time, 0.04);
    // Round trip: the written Euler angles reproduce the rotation.
    const Clip back = parse_bvh(write_bvh(c), "orders-back.bvh");
    EXPECT_LT(max_position_difference(c, back), 1e-9);
    EXPECT_EQ(back.skeleton.joint(1).channels, c.skeleton.joint(1).channels);
  }
}

TEST(BvhChannels, PositionChannelsReplaceTheirOffsetComponents) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 100 200 300\n CHANNELS 2 Yposition Xposition\n"
      " JOINT c\n {\n  OFFSET 1 2 3\n  CHANNELS 4 Zrotation Zposition Xrotation Yrotation\n"
      "  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n"
      "5 6 90 -7 0 0\n1e1 -2.5E+0 0 8 0 0\n";
  const Clip c = parse_bvh(text, "positions.bvh");
  ASSERT_EQ(c.frame_count(), 2);
  // Root: Yposition = 5, Xposition = 6, z keeps the offset 300.
  EXPECT_DOUBLE_EQ(c.translation(0, 0).x, 6);
  EXPECT_DOUBLE_EQ(c.translation(0, 0).y, 5);
  EXPECT_DOUBLE_EQ(c.translation(0, 0).z, 300);
  EXPECT_DOUBLE_EQ(c.translation(1, 0).x, -2.5);
  EXPECT_DOUBLE_EQ(c.translation(1, 0).y, 10);
  // Child: Zposition replaces z only.
  EXPECT_DOUBLE_EQ(c.translation(0, 1).x, 1);
  EXPECT_DOUBLE_EQ(c.translation(0, 1).z, -7);
  EXPECT_NEAR(geodesic_angle(c.rotation(0, 1), quat_from_axis_angle({0, 0, 1}, kPi / 2)), 0, 1e-12);
  const Clip back = parse_bvh(write_bvh(c), "positions-back.bvh");
  EXPECT_EQ(back.skeleton.joint(1).channels, c.skeleton.joint(1).channels);
  EXPECT_LT(max_position_difference(c, back), 1e-9);
  EXPECT_DOUBLE_EQ(back.skeleton.joint(0).offset.z, 300);
}

TEST(BvhChannels, SubsetOfRotationAxesRoundTrips) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT knee\n {\n  OFFSET 0 -40 0\n  CHANNELS 1 Xrotation\n"
      "  JOINT ankle\n  {\n   OFFSET 0 -40 0\n   CHANNELS 2 Yrotation Xrotation\n"
      "   End Site\n   {\n    OFFSET 0 0 10\n   }\n  }\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.01\n"
      "0 90 0 10 20 -30\n0 91 0 170 -179 45\n0 92 0 -170 5 5\n";
  const Clip c = parse_bvh(text, "subset.bvh");
  const Clip back = parse_bvh(write_bvh(c), "subset-back.bvh");
  EXPECT_LT(max_position_difference(c, back), 1e-9);
}

TEST(BvhChannels, JointWithoutChannelsKeepsItsRestPose) {
  const std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 1 Yrotation\n"
      " JOINT fixed\n {\n  OFFSET 3 0 0\n  CHANNELS 0\n"
      "  End Site\n  {\n   OFFSET 1 0 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n90\n";
  const Clip c = parse_bvh(text, "nochannels.bvh");
  const auto pos = joint_positions(c);
  EXPECT_NEAR(pos[1].z, -3, 1e-12);  // 90° about y takes +x to −z
  const Clip back = parse_bvh(write_bvh(c), "nochannels-back.bvh");
  EXPECT_LT(max_position_difference(c, back), 1e-12);
}

TEST(BvhChannels, WriterKeepsEulerAnglesContinuous) {
  // A joint spinning about Y past ±180° must not jump by 360° in the file.
  std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
      " End Site\n {\n  OFFSET 1 0 0\n }\n}\nMOTION\nFrames: 8\nFrame Time: 0.1\n";
  for (int f = 0; f < 8; ++f) text += "0 0 " + std::to_string(150 + 10 * f) + "\n";
  const Clip c = parse_bvh(text, "spin.bvh");
  const std::string out = write_bvh(c);
  const Clip back = parse_bvh(out, "spin-back.bvh");
  EXPECT_LT(max_position_difference(c, back), 1e-9);
  const auto motion = out.substr(out.find("Frame Time:"));
  // The last frame is 220°, written as 220 (not −140).
  EXPECT_NE(motion.find("0 0 220"), std::string::npos) << motion;
}

TEST(BvhChannels, RandomPosesRoundTripExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-180, 180), pos(-500, 500);
  std::string text =
      "HIERARCHY\nROOT hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n"
      " JOINT spine\n {\n  OFFSET 0 10 0\n  CHANNELS 6 Xposition Yposition Zposition Yrotation Zrotation Xrotation\n"
      "  JOINT head\n  {\n   OFFSET 0 30 0\n   CHANNELS 3 Xrotation Zrotation Yrotation\n"
      "   End Site\n   {\n    OFFSET 0 15 0\n   }\n  }\n }\n}\nMOTION\nFrames: 50\nFrame Time: 0.0333333\n";
  for (int f = 0; f < 50; ++f) {
    for (int k = 0; k < 3; ++k) text += std::to_string(pos(rng)) + " ";
    for (int k = 0; k < 3; ++k) text += std::to_string(ang(rng)) + " ";
    for (int k = 0; k < 3; ++k) text += std::to_string(pos(rng) / 50) + " ";
    for (int k = 0; k < 6; ++k) text += std::to_string(ang(rng)) + (k == 5 ? "\n" : " ");
  }
  const Clip c = parse_bvh(text, "random.bvh");
  const Clip once = parse_bvh(write_bvh(c), "random-1.bvh");
  const Clip twice = parse_bvh(write_bvh(once), "random-2.bvh");
  EXPECT_LT(max_position_difference(c, once), 1e-6);
  EXPECT_LT(max_position_difference(once, twice), 1e-6);
  EXPECT_EQ(twice.frame_count(), 50);
}

TEST(BvhChannels, WriteFileIsAtomicAndReadable) {
  troupe::test::ScratchDir dir("bvhwrite");
  const std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 1 Yrotation\n End Site\n {\n  OFFSET 1 0 0\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.5\n45\n";
  const Clip c = parse_bvh(text, "small.bvh");
  const std::string path = dir.file("out.bvh");
  write_bvh_file(c, path);
  const Clip back = read_bvh_file(path);
  EXPECT_EQ(back.frame_count(), 1);
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  // Writing into a missing folder fails cleanly and names the path.
  try {
    write_bvh_file(c, dir.file("missing/out.bvh"));
    FAIL() << "expected an error";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/out.bvh"), std::string::npos);
  }
}
