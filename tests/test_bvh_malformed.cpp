// The BVH reader on malformed and edge-case input: every file of
// tests/data/malformed must be a ParseError naming the file, the right 1-based
// line and what was expected; every file of tests/data/valid must parse with
// the right values; truncations, byte flips and random junk must never crash,
// never silently lose frames and never make the reader allocate for an absurd
// 'Frames:' count.
//
// Lines of end-of-file errors: the reader names the last line that had
// content (so the line exists in the file), see next_token() in
// motion/bvh_reader.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <new>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "motion/bvh.h"
#include "motion/euler.h"
#include "motion/quat.h"
#include "test_support.h"

// ---------------------------------------------------------------------------
// Allocation guard. While a limit is armed, a single allocation larger than
// the limit is refused with std::bad_alloc (and its size recorded) instead of
// being attempted, so a reader that trusts an absurd frame count fails this
// test cleanly instead of exhausting the machine's memory. Replacing the
// global operator new is allowed in a program; the array, nothrow and sized
// forms of the standard library forward to these two.
namespace {
std::atomic<std::size_t> g_alloc_limit{std::numeric_limits<std::size_t>::max()};
std::atomic<std::size_t> g_alloc_refused{0};
std::atomic<std::size_t> g_alloc_peak{0};
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  if (size > g_alloc_limit.load(std::memory_order_relaxed)) {
    g_alloc_refused.store(size, std::memory_order_relaxed);
    throw std::bad_alloc();
  }
  std::size_t peak = g_alloc_peak.load(std::memory_order_relaxed);
  while (size > peak && !g_alloc_peak.compare_exchange_weak(peak, size, std::memory_order_relaxed)) {}
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Not inlined, so that GCC does not see new-expressions paired with free().
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace troupe::motion;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// No single allocation while parsing these small inputs may exceed this.
constexpr std::size_t kAllocationLimit = std::size_t{64} << 20;

class AllocationLimit {
 public:
  explicit AllocationLimit(std::size_t bytes) {
    g_alloc_refused = 0;
    g_alloc_peak = 0;
    g_alloc_limit = bytes;
  }
  ~AllocationLimit() { g_alloc_limit = std::numeric_limits<std::size_t>::max(); }
  AllocationLimit(const AllocationLimit&) = delete;
  AllocationLimit& operator=(const AllocationLimit&) = delete;
};

// What came out of one parse: a clip, a ParseError, or something else (a
// refused giant allocation or another exception type) described in `other`.
struct Outcome {
  bool ok = false;
  Clip clip;
  bool parse_error = false;
  std::string what, file, detail;
  long line = -1;
  std::string other;
};

template <typename Fn>
Outcome run_guarded(Fn&& parse) {
  Outcome o;
  try {
    Clip c;
    {
      AllocationLimit limit(kAllocationLimit);
      c = parse();
    }
    o.ok = true;
    o.clip = std::move(c);
  } catch (const troupe::base::ParseError& e) {
    o.parse_error = true;
    o.what = e.what();
    o.file = e.file();
    o.detail = e.detail();
    o.line = e.line();
  } catch (const std::bad_alloc&) {
    o.other = "std::bad_alloc (a single allocation of " + std::to_string(g_alloc_refused.load()) +
              " bytes was refused; the limit is " + std::to_string(kAllocationLimit) + ")";
  } catch (const std::exception& e) {
    o.other = std::string("an exception that is not a ParseError: ") + e.what();
  }
  return o;
}

Outcome parse_text(const std::string& text, const std::string& name) {
  return run_guarded([&] { return parse_bvh(text, name); });
}
Outcome parse_path(const std::string& path) {
  return run_guarded([&] { return read_bvh_file(path); });
}

std::string describe(const Outcome& o) {
  if (o.ok)
    return "parsed OK: " + std::to_string(o.clip.joint_count()) + " joints, " + std::to_string(o.clip.frame_count()) +
           " frames";
  if (o.parse_error) return "ParseError: " + o.what;
  return o.other;
}

// 1 + the number of line ends: the number of the text's last line.
long last_line(const std::string& text) { return 1 + static_cast<long>(std::count(text.begin(), text.end(), '\n')); }

bool has_control_bytes(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c < 0x20 || c == 0x7f;
  });
}

// Checks the shape every ParseError of parse_bvh(text, name) must have.
void expect_well_formed_error(const Outcome& o, const std::string& name, const std::string& text,
                              const std::string& context) {
  ASSERT_TRUE(o.parse_error) << context << ": " << describe(o);
  EXPECT_EQ(o.file, name) << context;
  EXPECT_GE(o.line, 1) << context << ": " << o.what;
  EXPECT_LE(o.line, last_line(text)) << context << ": " << o.what;
  const std::string prefix = name + ":" + std::to_string(o.line) + ": ";
  EXPECT_EQ(o.what.substr(0, prefix.size()), prefix) << context;
  EXPECT_FALSE(o.detail.empty()) << context;
}

std::string read_text(const std::string& path) { return troupe::base::read_file(path); }

std::string malformed(const std::string& name) { return troupe::test::corpus_dir() + "/malformed/" + name; }
std::string valid(const std::string& name) { return troupe::test::corpus_dir() + "/valid/" + name; }

// ---------------------------------------------------------------------------
// The malformed corpus. Most files are variants of one 3-joint skeleton
// (Hips 6 channels, Spine 3, Head 3 + End Site; 12 values a frame) whose
// hierarchy is lines 1-20, MOTION line 21, Frames: 22, Frame Time: 23 and
// frames lines 24-26.

struct Case {
  const char* file;
  long line;
  const char* substring;  // a distinctive part of the message
};

const Case kCases[] = {
    // Empty, blank and binary input.
    {"empty.bvh", 1, "empty file: expected 'HIERARCHY'"},
    {"only_whitespace.bvh", 1, "expected 'HIERARCHY', got end of file"},
    {"binary_junk.bvh", 1, "expected 'HIERARCHY', got '\\x00\\x01\\x02\\xff\\xfe\\x1b[31mBVH"},
    // Header keywords.
    {"missing_hierarchy_keyword.bvh", 1, "expected 'HIERARCHY', got 'ROOT'"},
    {"misspelt_hierarchy_after_blank_lines.bvh", 3, "expected 'HIERARCHY', got 'HIERACHY'"},
    {"missing_root.bvh", 2, "expected 'ROOT', got 'JOINT'"},
    {"root_without_name.bvh", 2, "expected a ROOT name"},
    {"joint_without_name.bvh", 6, "expected a JOINT name"},
    // Truncated files (end-of-file errors name the last line with content).
    {"truncated_mid_hierarchy.bvh", 9, "inside joint 'Spine', got end of file"},
    {"truncated_mid_offset_no_newline.bvh", 8, "expected a number for OFFSET z, got end of file"},
    {"truncated_mid_channel_list.bvh", 9, "expected 3 channel names for joint 'Spine' (1 read), got end of file"},
    {"truncated_in_motion_header.bvh", 22, "expected 'Frame' (as in 'Frame Time:'), got end of file"},
    {"truncated_after_frame_time.bvh", 23, "file ends after 0 frames, but 'Frames:' says 3"},
    {"truncated_mid_frame_line.bvh", 25, "expected 12 values on frame line 2, got 5"},
    {"truncated_mid_frame_data.bvh", 25, "file ends after 2 frames, but 'Frames:' says 3"},
    // Braces.
    {"missing_open_brace_root.bvh", 3, "expected '{' after ROOT Hips, got 'OFFSET'"},
    {"missing_open_brace_joint.bvh", 7, "expected '{' after JOINT Spine, got 'OFFSET'"},
    {"missing_open_brace_end_site.bvh", 15, "expected '{' after End Site, got 'OFFSET'"},
    {"missing_closing_brace_root.bvh", 20, "inside joint 'Hips', got 'MOTION'"},
    {"missing_closing_brace_joint.bvh", 20, "inside joint 'Hips', got 'MOTION'"},
    {"extra_closing_brace.bvh", 21, "expected 'MOTION', got an extra '}'"},
    {"unknown_keyword_in_joint.bvh", 10, "inside joint 'Spine', got 'JIONT'"},
    // OFFSET and CHANNELS.
    {"missing_offset.bvh", 8, "expected 'OFFSET', got 'CHANNELS'"},
    {"offset_non_numeric.bvh", 8, "expected a number for OFFSET y, got 'ten'"},
    {"offset_missing_component.bvh", 9, "expected a number for OFFSET z, got 'CHANNELS'"},
    {"missing_channels.bvh", 9, "expected 'CHANNELS' after OFFSET of joint 'Spine', got 'JOINT'"},
    // Five names for six channels: the sixth "name" is the JOINT on the next line.
    {"channels_count_6_lists_5.bvh", 6, "expected 6 channel names for joint 'Hips' (5 read), got 'JOINT'"},
    {"channels_count_3_lists_4.bvh", 9, "inside joint 'Spine', got 'Xposition'"},
    {"channels_count_7.bvh", 5, "expected a channel count from 0 to 6 for joint 'Hips', got '7'"},
    {"channels_count_abc.bvh", 5, "expected a channel count from 0 to 6 for joint 'Hips', got 'abc'"},
    {"channels_count_negative.bvh", 9, "channel count from 0 to 6 for joint 'Spine', got '-3'"},
    {"channel_unknown_name.bvh", 9, "got 'Wrotation'"},
    {"channel_duplicate.bvh", 13, "channel Zrotation appears twice on joint 'Head'"},
    // A second hierarchy, a missing MOTION.
    {"second_root.bvh", 21, "got a second 'ROOT'"},
    {"second_root_inside_hierarchy.bvh", 10, "got a second 'ROOT'"},
    {"missing_motion.bvh", 21, "expected 'MOTION' after the hierarchy, got 'Frames:'"},
    {"missing_motion_at_end_of_file.bvh", 20, "expected 'MOTION' after the hierarchy, got end of file"},
    // Frames:
    {"frames_keyword_missing.bvh", 22, "expected 'Frames:' after MOTION, got 'Frame:'"},
    {"frames_negative.bvh", 22, "expected a non-negative whole number of frames after 'Frames:', got '-1'"},
    {"frames_non_numeric.bvh", 22, "whole number of frames after 'Frames:', got 'three'"},
    {"frames_fractional.bvh", 22, "whole number of frames after 'Frames:', got '2.5'"},
    {"frames_overflow_long_long.bvh", 22, "got '99999999999999999999'"},
    {"frames_huge_9999999999.bvh", 25, "file ends after 2 frames, but 'Frames:' says 9999999999"},
    {"frames_huge_2000000000.bvh", 25, "file ends after 2 frames, but 'Frames:' says 2000000000"},
    {"fewer_frame_lines_than_frames.bvh", 26, "file ends after 3 frames, but 'Frames:' says 4"},
    {"more_frame_lines_than_frames.bvh", 26, "expected the end of the file after 2 frames"},
    // A skeleton without channels reads no frame lines, so an absurd count
    // must be refused on the Frames: line (12) itself.
    {"no_channels_huge_frames.bvh", 12, "Frames: 2000000000 is not plausible"},
    // Frame Time:
    {"frame_time_zero.bvh", 23, "expected a positive frame time in seconds after 'Frame Time:', got '0'"},
    {"frame_time_negative.bvh", 23, "positive frame time in seconds after 'Frame Time:', got '-0.0333333'"},
    {"frame_time_non_numeric.bvh", 23, "positive frame time in seconds after 'Frame Time:', got 'fast'"},
    {"frame_time_nan.bvh", 23, "positive frame time in seconds after 'Frame Time:', got 'nan'"},
    {"frame_time_keyword_missing.bvh", 23, "expected 'Time:' after 'Frame', got 'Rate:'"},
    {"frame_data_on_frame_time_line.bvh", 23, "expected the end of the line after the frame time, got '0'"},
    // Frame values.
    {"frame_value_non_numeric.bvh", 25, "expected a number for value 5 of frame 2, got 'abc'"},
    {"frame_value_plus_minus.bvh", 25, "expected a number for value 5 of frame 2, got '+-5'"},
    {"frame_value_hex.bvh", 26, "expected a number for value 4 of frame 3, got '0x14'"},
    {"frame_value_decimal_comma.bvh", 24, "expected a number for value 5 of frame 1, got '0,5'"},
    {"frame_value_nan.bvh", 24, "expected a number for value 6 of frame 1, got 'nan'"},
    {"frame_value_inf.bvh", 26, "expected a number for value 12 of frame 3, got '-inf'"},
    {"frame_value_out_of_range.bvh", 25, "expected a number for value 9 of frame 2, got '1e999'"},
    {"frame_value_nul_byte.bvh", 24, "expected a number for value 3 of frame 1, got '\\x00'"},
    {"frame_line_too_few_values.bvh", 25, "expected 12 values on frame line 2, got 11"},
    {"frame_line_too_many_values.bvh", 25, "expected 12 values on frame line 2, got more: '7'"},
    // A bare CR (no LF) ends a frame line early; it is not a line end.
    {"frame_line_bare_cr.bvh", 24, "expected 12 values on frame line 1, got 6"},
    // CRLF line ends: every CRLF counts as one line.
    {"crlf_missing_open_brace.bvh", 11, "expected '{' after JOINT Head, got 'OFFSET'"},
    {"crlf_frame_value_non_numeric.bvh", 26, "expected a number for value 10 of frame 3, got 'x'"},
    {"crlf_truncated_mid_frame_data.bvh", 25, "file ends after 2 frames, but 'Frames:' says 3"},
};

// Test names show the file, not the bytes of the struct.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class MalformedBvh : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedBvh, IsAParseErrorNamingFileLineAndExpectation) {
  const Case& c = GetParam();
  const std::string path = malformed(c.file);
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path;
  const Outcome o = parse_path(path);
  ASSERT_TRUE(o.parse_error) << path << ": " << describe(o);
  EXPECT_EQ(o.file, path);
  EXPECT_EQ(o.line, c.line) << o.what;
  const std::string prefix = path + ":" + std::to_string(c.line) + ": ";
  EXPECT_EQ(o.what.substr(0, prefix.size()), prefix) << o.what;
  EXPECT_NE(o.what.find(c.substring), std::string::npos)
      << "message: " << o.what << "\nexpected to contain: " << c.substring;
  EXPECT_EQ(o.what, prefix + o.detail);
  EXPECT_FALSE(has_control_bytes(o.what)) << o.what;
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedBvh, ::testing::ValuesIn(kCases), troupe::test::corpus_case_name<Case>);

TEST(MalformedBvhCorpus, EveryFileHasAnExpectationAndViceVersa) {
  std::set<std::string> in_table, on_disk;
  for (const Case& c : kCases) EXPECT_TRUE(in_table.insert(c.file).second) << "listed twice: " << c.file;
  for (const auto& e : std::filesystem::directory_iterator(troupe::test::corpus_dir() + "/malformed"))
    on_disk.insert(e.path().filename().string());
  for (const auto& f : on_disk) EXPECT_TRUE(in_table.count(f)) << "no expectation for malformed/" << f;
  for (const auto& f : in_table) EXPECT_TRUE(on_disk.count(f)) << "missing file malformed/" << f;
}

TEST(MalformedBvhCorpus, MissingFileAndDirectoryAreParseErrorsWithoutLine) {
  troupe::test::ScratchDir dir("bvh-missing");
  for (const std::string& path : {dir.file("absent.bvh"), dir.path().string()}) {
    const Outcome o = parse_path(path);
    ASSERT_TRUE(o.parse_error) << path << ": " << describe(o);
    EXPECT_EQ(o.line, 0);
    EXPECT_EQ(o.file, path);
    EXPECT_EQ(o.what.substr(0, path.size() + 2), path + ": ") << o.what;
  }
}

// ---------------------------------------------------------------------------
// Generated hostile input.

// A root with `root_channels` and `zero_channel_joints` children without
// channels; the header up to and including the Frame Time line.
std::string many_joints_header(int zero_channel_joints, const std::string& root_channels, long long frames) {
  std::string s = "HIERARCHY\nROOT r\n{\n  OFFSET 0 0 0\n  CHANNELS " + root_channels + "\n";
  for (int i = 0; i < zero_channel_joints; ++i)
    s += "  JOINT j" + std::to_string(i) + " {\n    OFFSET 0 1 0 CHANNELS 0 }\n";
  s += "}\nMOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.04\n";
  return s;
}

TEST(MalformedBvhAllocation, HugeFrameCountWithoutChannelsIsRefusedOnTheFramesLine) {
  // 1000 joints, no channels at all, Frames: 1000000: nothing in the file
  // backs the count, and honouring it means 10^9 joint poses (56 GB).
  const std::string text = many_joints_header(999, "0", 1000000);
  const long frames_line = last_line(text) - 2;  // the text ends with "Frames: …\nFrame Time: …\n"
  const Outcome o = parse_text(text, "no-channels.bvh");
  ASSERT_TRUE(o.parse_error) << describe(o);
  EXPECT_EQ(o.line, frames_line) << o.what;
  EXPECT_NE(o.what.find("not plausible"), std::string::npos) << o.what;
}

TEST(MalformedBvhAllocation, HugeFrameCountWithFewChannelsAndManyJointsAllocatesLittle) {
  // One channel for 2001 joints, Frames: 10^9, one real frame line and then
  // 100 kB of junk: the reader must fail on the junk line without first
  // reserving room for the frames that 100 kB could hold × 2001 joints.
  const int joints = 2000;
  std::string text = many_joints_header(joints, "1 Yposition", 1000000000) + "0\n";
  const long junk_line = last_line(text);
  for (int i = 0; i < 2000; ++i) text += "x x x x x x x x x x x x x x x x x x x x x x x x x\n";
  const Outcome o = parse_text(text, "few-channels.bvh");
  ASSERT_TRUE(o.parse_error) << describe(o);
  EXPECT_EQ(o.line, junk_line) << o.what;
  EXPECT_NE(o.what.find("expected a number for value 1 of frame 2, got 'x'"), std::string::npos) << o.what;
}

TEST(MalformedBvhAllocation, HugeFrameCountsFailAfterTheLastFrameLine) {
  for (const char* count : {"2000000000", "9999999999", "9223372036854775807"}) {
    const std::string text =
        "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\n"
        "Frames: " +
        std::string(count) + "\nFrame Time: 0.04\n1 2 3\n4 5 6\n";
    const Outcome o = parse_text(text, "huge.bvh");
    ASSERT_TRUE(o.parse_error) << count << ": " << describe(o);
    EXPECT_EQ(o.line, 11) << o.what;
    EXPECT_NE(o.what.find("file ends after 2 frames, but 'Frames:' says " + std::string(count)), std::string::npos)
        << o.what;
    EXPECT_LT(g_alloc_peak.load(), std::size_t{1} << 20) << count;
  }
}

TEST(MalformedBvhMessages, ControlBytesInJointNamesAreEscaped) {
  // A name is copied into messages; a terminal escape sequence in it must
  // not reach the terminal raw.
  const std::string text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 1 Yposition\n JOINT \x1b[2J\x07"
      "Evil\n"
      " OFFSET 0 0 0\n";
  const Outcome o = parse_text(text, "escape.bvh");
  ASSERT_TRUE(o.parse_error) << describe(o);
  EXPECT_EQ(o.line, 6);  // the name itself is refused: names reach JSON, glTF and database metadata
  EXPECT_NE(o.what.find("printable UTF-8"), std::string::npos) << o.what;
  EXPECT_NE(o.what.find("Evil"), std::string::npos) << o.what;
  EXPECT_FALSE(has_control_bytes(o.what)) << o.what;
}

TEST(MalformedBvhMessages, JointNamesThatAreNotUtf8AreRefused) {
  for (const char* name : {"bad\xff", "trunc\xc3", "overlong\xc0\xaf", "surrogate\xed\xa0\x80"}) {
    const std::string text = std::string("HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT ") + name + "\n";
    const Outcome o = parse_text(text, "utf8.bvh");
    ASSERT_TRUE(o.parse_error) << describe(o);
    EXPECT_EQ(o.line, 6) << o.what;
    EXPECT_NE(o.what.find("printable UTF-8"), std::string::npos) << o.what;
  }
  EXPECT_FALSE(parse_text("HIERARCHY\nROOT H\xc3\xbc"
                          "fte\n{\n OFFSET 0 0 0\n CHANNELS 0\n End Site\n {\n OFFSET 0 1 0\n }\n}\n"
                          "MOTION\nFrames: 0\nFrame Time: 0.04\n",
                          "ok.bvh")
                   .parse_error);
}

TEST(MalformedBvhJunk, RandomBytesAreParseErrors) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 600);
  const std::string prefixes[] = {"", "HIERARCHY\n", "HIERARCHY\nROOT junk\n{\n OFFSET 0 0 0\n CHANNELS 2 "};
  for (int i = 0; i < 300; ++i) {
    std::string text = prefixes[i % 3];
    const int n = len(rng);
    for (int k = 0; k < n; ++k) text += static_cast<char>(byte(rng));
    const Outcome o = parse_text(text, "junk.bvh");
    expect_well_formed_error(o, "junk.bvh", text, "junk #" + std::to_string(i));
    EXPECT_FALSE(has_control_bytes(o.what)) << o.what;
  }
}

// Every prefix of a valid file either fails with a well-formed ParseError or
// parses to the whole file's skeleton and frame count.
TEST(MalformedBvhTruncation, EveryPrefixOfEveryValidFileFailsCleanlyOrKeepsAllFrames) {
  for (const auto& e : std::filesystem::directory_iterator(troupe::test::corpus_dir() + "/valid")) {
    const std::string text = read_text(e.path().string());
    const Outcome full = parse_text(text, "full.bvh");
    if (!full.ok) continue;  // reported by the ValidBvh tests
    int ok = 0;
    for (std::size_t k = 0; k < text.size(); ++k) {
      const std::string prefix = text.substr(0, k);
      const std::string context = e.path().filename().string() + " cut at byte " + std::to_string(k);
      const Outcome o = parse_text(prefix, "cut.bvh");
      if (o.ok) {
        ++ok;
        EXPECT_EQ(o.clip.frame_count(), full.clip.frame_count()) << context;
        EXPECT_EQ(o.clip.joint_count(), full.clip.joint_count()) << context;
      } else {
        expect_well_formed_error(o, "cut.bvh", prefix, context);
      }
      if (::testing::Test::HasFailure()) return;
    }
    // Cutting only the final line end (or nothing meaningful) still parses.
    EXPECT_GE(ok, 1) << e.path();
  }
}

// The number after "Frames:" in text, or -1.
long long frames_header(const std::string& text) {
  const auto m = text.find("MOTION");
  if (m == std::string::npos) return -1;
  auto p = text.find("Frames:", m);
  if (p == std::string::npos) return -1;
  p += 7;
  while (p < text.size() && (text[p] == ' ' || text[p] == '\t' || text[p] == '\r' || text[p] == '\n')) ++p;
  long long n = 0;
  bool any = false;
  while (p < text.size() && text[p] >= '0' && text[p] <= '9' && n < 1000000000000LL) {
    n = n * 10 + (text[p++] - '0');
    any = true;
  }
  return any ? n : -1;
}

TEST(MalformedBvhMutation, RandomByteFlipsFailCleanlyOrParseConsistently) {
  std::vector<std::string> seeds;
  for (const char* f : {"channel_subsets_all_orders.bvh", "tabs_crlf_scientific.bvh", "brace_on_name_line.bvh"})
    seeds.push_back(read_text(valid(f)));
  seeds.push_back(read_text(malformed("fewer_frame_lines_than_frames.bvh")));  // off by one in Frames: only
  static const char kInteresting[] = "\n\r\t {}-+.e0123456789\0\x1b:";
  const std::string interesting(kInteresting, sizeof kInteresting - 1);  // keeps the NUL
  std::mt19937 rng(1234567);
  int parsed = 0, errors = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string text = seeds[static_cast<std::size_t>(i) % seeds.size()];
    const int flips = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0:
          text[at] = static_cast<char>(rng() % 256);
          break;
        case 1:
          text[at] = interesting[rng() % interesting.size()];
          break;
        case 2:
          text.erase(at, 1);
          break;
        default:
          text.insert(at, 1, interesting[rng() % interesting.size()]);
          break;
      }
    }
    const std::string context = "mutation #" + std::to_string(i);
    const Outcome o = parse_text(text, "flip.bvh");
    if (o.ok) {
      ++parsed;
      const Clip& c = o.clip;
      const auto J = static_cast<std::size_t>(c.joint_count());
      ASSERT_GE(c.joint_count(), 1) << context;
      EXPECT_EQ(c.rotations.size(), static_cast<std::size_t>(c.frame_count()) * J) << context;
      EXPECT_EQ(c.translations.size(), c.rotations.size()) << context;
      EXPECT_EQ(c.frame_count(), frames_header(text)) << context;
      EXPECT_TRUE(std::isfinite(c.frame_time) && c.frame_time > 0) << context;
      for (std::size_t k = 0; k < c.rotations.size(); ++k) {
        EXPECT_TRUE(is_finite(c.rotations[k]) && is_finite(c.translations[k])) << context;
        EXPECT_NEAR(norm(c.rotations[k]), 1.0, 1e-9) << context;
      }
    } else {
      ++errors;
      expect_well_formed_error(o, "flip.bvh", text, context);
      EXPECT_FALSE(has_control_bytes(o.what)) << context << ": " << o.what;
    }
    if (::testing::Test::HasFailure()) return;
  }
  // Both outcomes occur, so the mutations are neither all fatal nor all harmless.
  EXPECT_GT(parsed, 100);
  EXPECT_GT(errors, 1000);
}

// ---------------------------------------------------------------------------
// Valid edge cases.

void expect_vec(const Vec3& v, double x, double y, double z, const std::string& what) {
  EXPECT_NEAR(v.x, x, 1e-12) << what;
  EXPECT_NEAR(v.y, y, 1e-12) << what;
  EXPECT_NEAR(v.z, z, 1e-12) << what;
}

// The Euler angles (degrees) of q in `order`, through quat_to_euler.
Vec3 euler_deg(const Quat& q, const char* order) { return quat_to_euler(q, *parse_rotation_order(order)) * (1 / kDeg); }

Clip read_valid(const std::string& name) {
  const Outcome o = parse_path(valid(name));
  EXPECT_TRUE(o.ok) << name << ": " << describe(o);
  return o.clip;
}

TEST(ValidBvh, TabsCrlfScientificNotationAndExplicitPlus) {
  const Clip c = read_valid("tabs_crlf_scientific.bvh");
  ASSERT_EQ(c.joint_count(), 2);
  ASSERT_EQ(c.frame_count(), 2);
  EXPECT_DOUBLE_EQ(c.frame_time, 3.3333333e-02);
  EXPECT_EQ(c.skeleton.joint(0).name, "Hips");
  EXPECT_EQ(c.skeleton.joint(1).name, "Chest");
  expect_vec(c.skeleton.joint(0).offset, 10, -0.25, 3, "root OFFSET 1e1 -2.5E-1 +3");
  expect_vec(c.skeleton.joint(1).offset, 0, 15, 0, "Chest OFFSET 0 1.5e+01 0");
  ASSERT_EQ(c.skeleton.end_sites().size(), 1u);
  expect_vec(c.skeleton.end_sites()[0].offset, 0, 5, 0, "End Site");
  // Frame 1: +1e2 -2.5e+1 1E-3, Yrotation 45.
  expect_vec(c.translation(0, 0), 100, -25, 0.001, "root position, frame 1");
  const Vec3 r0 = euler_deg(c.rotation(0, 0), "YXZ");
  expect_vec(r0 * kDeg, 45 * kDeg, 0, 0, "root rotation, frame 1");
  // Chest: Zrotation 0, Xrotation +9e1, Yrotation 0.
  EXPECT_NEAR(geodesic_angle(c.rotation(0, 1), quat_from_axis_angle({1, 0, 0}, 90 * kDeg)), 0, 1e-12);
  expect_vec(c.translation(0, 1), 0, 15, 0, "Chest keeps its offset");
  // Frame 2 (no final line end): -1.25e2 0.5e1 +0, X -3e1; Chest 1e1 2e1 3e1.
  expect_vec(c.translation(1, 0), -125, 5, 0, "root position, frame 2");
  expect_vec(euler_deg(c.rotation(1, 0), "YXZ") * kDeg, 0, -30 * kDeg, 0, "root rotation, frame 2");
  expect_vec(euler_deg(c.rotation(1, 1), "ZXY") * kDeg, 10 * kDeg, 20 * kDeg, 30 * kDeg, "Chest, frame 2");
}

TEST(ValidBvh, ChannelSubsetsAllSixOrdersAndAJointWithoutChannels) {
  const Clip c = read_valid("channel_subsets_all_orders.bvh");
  ASSERT_EQ(c.joint_count(), 8);
  ASSERT_EQ(c.frame_count(), 2);
  EXPECT_DOUBLE_EQ(c.frame_time, 0.04);
  EXPECT_EQ(c.skeleton.channel_count(), 21);
  EXPECT_EQ(c.skeleton.end_sites().size(), 6u);
  // Root: three position channels and no rotation.
  EXPECT_EQ(c.skeleton.joint(0).channels,
            (std::vector<Channel>{Channel::Xposition, Channel::Yposition, Channel::Zposition}));
  expect_vec(c.translation(0, 0), 1.5, 2.5, -3.5, "root, frame 1");
  expect_vec(c.translation(1, 0), -10, 100, 1000, "root, frame 2");
  EXPECT_NEAR(geodesic_angle(c.rotation(0, 0), Quat::identity()), 0, 1e-15);
  const char* orders[6] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  const double angles[6][3] = {{10, -20, 30}, {-40, 50, 60},   {70, 80, -170},
                               {5, -85, 95},  {-120, 15, 179}, {33, 44, -55}};
  for (int i = 0; i < 6; ++i) {
    const int j = i + 1;
    ASSERT_EQ(c.skeleton.joint(j).name, std::string("j_") + orders[i]);
    EXPECT_EQ(c.skeleton.joint(j).parent, 0);
    EXPECT_EQ(c.skeleton.joint(j).rotation_channel_count(), 3);
    for (int f = 0; f < 2; ++f) {
      const double s = f == 0 ? 1 : -1;
      const Vec3 want{s * angles[i][0], s * angles[i][1], s * angles[i][2]};
      const std::string what = std::string(orders[i]) + ", frame " + std::to_string(f + 1);
      // The rotation multiplies the axes in file order …
      EXPECT_NEAR(geodesic_angle(c.rotation(f, j), euler_to_quat(want * kDeg, *parse_rotation_order(orders[i]))), 0,
                  1e-12)
          << what;
      // … and converts back to the file's angles.
      const Vec3 got = euler_deg(c.rotation(f, j), orders[i]);
      EXPECT_NEAR(got.x, want.x, 1e-9) << what;
      EXPECT_NEAR(got.y, want.y, 1e-9) << what;
      EXPECT_NEAR(got.z, want.z, 1e-9) << what;
      expect_vec(c.translation(f, j), i + 1, 0, 0, what + " keeps its offset");
    }
  }
  // The joint without channels stays at rest.
  EXPECT_EQ(c.skeleton.joint(7).name, "fixed");
  EXPECT_EQ(c.skeleton.joint(7).parent, 6);
  EXPECT_TRUE(c.skeleton.joint(7).channels.empty());
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(geodesic_angle(c.rotation(f, 7), Quat::identity()), 0, 1e-15);
    expect_vec(c.translation(f, 7), 0, 7, -2, "fixed");
  }
}

TEST(ValidBvh, ZeroFrames) {
  const Clip c = read_valid("zero_frames.bvh");
  EXPECT_EQ(c.joint_count(), 3);
  EXPECT_EQ(c.frame_count(), 0);
  EXPECT_TRUE(c.rotations.empty());
  EXPECT_DOUBLE_EQ(c.frame_time, 0.0333333);
  EXPECT_EQ(c.skeleton.channel_count(), 12);
}

TEST(ValidBvh, BraceOnTheNameLineNamesWithSpacesGluedHeaderNumbersBlankFrameLine) {
  const Clip c = read_valid("brace_on_name_line.bvh");
  ASSERT_EQ(c.joint_count(), 3);
  ASSERT_EQ(c.frame_count(), 3);
  EXPECT_DOUBLE_EQ(c.frame_time, 0.5);
  EXPECT_EQ(c.skeleton.joint(0).name, "Hips");
  EXPECT_EQ(c.skeleton.joint(1).name, "Left Upper Arm");
  EXPECT_EQ(c.skeleton.joint(2).name, "Right Upper Arm");
  EXPECT_EQ(c.skeleton.joint(2).parent, 0);
  ASSERT_EQ(c.skeleton.end_sites().size(), 2u);
  EXPECT_EQ(c.skeleton.end_sites()[0].parent, 1);
  expect_vec(c.skeleton.end_sites()[1].offset, -3, 0, 0, "right End Site");
  expect_vec(c.skeleton.joint(0).offset, 0, 90, 0, "root offset");
  expect_vec(c.translation(2, 0), 2, 92, 0, "root, frame 3");
  EXPECT_NEAR(euler_deg(c.rotation(1, 1), "ZXY").x, 20, 1e-9);
  EXPECT_NEAR(euler_deg(c.rotation(1, 2), "ZXY").x, -20, 1e-9);
  EXPECT_NEAR(euler_deg(c.rotation(2, 2), "ZXY").x, -30, 1e-9);
}

TEST(ValidBvh, FormFeedAndVerticalTabAreWhitespaceInFrameLinesToo) {
  // The hierarchy tokenizer already takes \f and \v as whitespace; frame
  // lines must agree (rather than report "got end of file" mid-file).
  const Clip c = read_valid("form_feed_vertical_tab.bvh");
  ASSERT_EQ(c.joint_count(), 1);
  ASSERT_EQ(c.frame_count(), 2);
  expect_vec(c.translation(0, 0), 1, 2, 3, "frame 1");
  expect_vec(c.translation(1, 0), 4, 5, 6, "frame 2");
}

TEST(ValidBvh, SkeletonWithoutChannelsHasRestFrames) {
  const Clip c = read_valid("no_channels.bvh");
  ASSERT_EQ(c.joint_count(), 1);
  ASSERT_EQ(c.frame_count(), 3);
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(geodesic_angle(c.rotation(f, 0), Quat::identity()), 0, 1e-15);
    expect_vec(c.translation(f, 0), 0, 0, 0, "rest");
  }
}

}  // namespace
