// The trajectory readers of `troupe crowd import` on the hand-made files of
// tests/data/trajectories: format detection from the content, the frame id
// x y text (TrajNet, Social-GAN), CSV with and without a header, and the
// homography. Every valid_* file parses to the values written in it; every
// other file is refused through import_trajectories with exactly the
// message listed here (file, 1-based line or 0 for the whole file, what was
// expected). Truncations and byte flips never crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <random>
#include <set>
#include <string>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/homography.h"
#include "crowd/import.h"
#include "crowd/trajectory_text.h"
#include "test_support.h"

namespace {

using troupe::crowd::TrackTable;

std::string corpus(const std::string& name) { return troupe::test::corpus_dir() + "/trajectories/" + name; }

std::string read(const std::string& name) { return troupe::base::read_file(corpus(name)); }

// ---------------------------------------------------------------- detection

TEST(TrajectoryFormat, EachValidFileIsToldFromItsContent) {
  using troupe::crowd::detect_trajectory_format;
  EXPECT_EQ(detect_trajectory_format(read("valid_social_gan.txt"), "a"), "frame-id-x-y");
  EXPECT_EQ(detect_trajectory_format(read("valid_trajnet.txt"), "a"), "frame-id-x-y");
  EXPECT_EQ(detect_trajectory_format(read("valid_pixels.txt"), "a"), "frame-id-x-y");
  EXPECT_EQ(detect_trajectory_format(read("valid_header_frames.csv"), "a"), "csv");
  EXPECT_EQ(detect_trajectory_format(read("valid_header_seconds.csv"), "a"), "csv");
  EXPECT_EQ(detect_trajectory_format(read("valid_headerless.csv"), "a"), "csv");
  EXPECT_EQ(detect_trajectory_format(
                troupe::base::read_file(troupe::test::corpus_dir() + "/malformed_obsmat/valid_observations.txt"), "a"),
            "obsmat");
  // The name says nothing: a .csv of 8 blank-separated numbers is obsmat.
  EXPECT_EQ(detect_trajectory_format("# c\n\n 1 2 3 4 5 6 7 8\n", "x.csv"), "obsmat");
  EXPECT_EQ(detect_trajectory_format("\t1\t2\t3\t4\n", "x.csv"), "frame-id-x-y");
}

// ---------------------------------------------------------------- valid files, values

TEST(TrajectoryText, SocialGanTabsAndFramesWrittenAsFloats) {
  const TrackTable t = troupe::crowd::parse_frame_id_xy(read("valid_social_gan.txt"), "sgan.txt");
  ASSERT_EQ(t.frames.size(), 24u);
  EXPECT_TRUE(t.timed.empty());
  EXPECT_EQ(t.columns, "");
  // "0.0\t1.0\t0.00\t1.00": frame first, then the id.
  EXPECT_EQ(t.frames[0].frame, 0);
  EXPECT_EQ(t.frames[0].id, 1);
  EXPECT_DOUBLE_EQ(t.frames[0].x, 0.0);
  EXPECT_DOUBLE_EQ(t.frames[0].y, 1.0);
  EXPECT_EQ(t.frames[0].line, 1);
  // Line 5: "30.0\t2.0\t8.00\t2.00".
  EXPECT_EQ(t.frames[4].frame, 30);
  EXPECT_EQ(t.frames[4].id, 2);
  EXPECT_DOUBLE_EQ(t.frames[4].x, 8.0);
  EXPECT_DOUBLE_EQ(t.frames[4].y, 2.0);
  EXPECT_EQ(t.frames[4].line, 5);
  std::set<long> ids;
  for (const auto& p : t.frames) ids.insert(p.id);
  EXPECT_EQ(ids, (std::set<long>{1, 2, 3}));
  EXPECT_EQ(t.frames.back().frame, 120);
  EXPECT_DOUBLE_EQ(t.frames.back().x, 4.4);
}

TEST(TrajectoryText, TrajNetSpacesAndCrlf) {
  const TrackTable t = troupe::crowd::parse_frame_id_xy(read("valid_trajnet.txt"), "tn.txt");
  ASSERT_EQ(t.frames.size(), 20u);
  EXPECT_EQ(t.frames[0].frame, 780);
  EXPECT_EQ(t.frames[0].id, 5);
  EXPECT_DOUBLE_EQ(t.frames[0].x, 1.0);
  EXPECT_DOUBLE_EQ(t.frames[0].y, 3.0);
  EXPECT_EQ(t.frames[19].frame, 840);
  EXPECT_EQ(t.frames[19].id, 7);
  EXPECT_DOUBLE_EQ(t.frames[19].y, 4.0);
  EXPECT_EQ(t.frames[19].line, 20);
}

TEST(TrajectoryCsv, HeaderInAnyOrderWithAliasesQuotesAndAnIgnoredColumn) {
  // Frame_ID, label ,pos_y,"Agent_ID",pos_x with CRLF line ends.
  const TrackTable t = troupe::crowd::parse_trajectory_csv(read("valid_header_frames.csv"), "h.csv");
  EXPECT_EQ(t.columns, "Agent_ID,Frame_ID,pos_x,pos_y");
  ASSERT_EQ(t.frames.size(), 16u);
  EXPECT_TRUE(t.timed.empty());
  // Line 4: "15,pedestrian,0.00,11,0.75".
  EXPECT_EQ(t.frames[2].id, 11);
  EXPECT_EQ(t.frames[2].frame, 15);
  EXPECT_DOUBLE_EQ(t.frames[2].x, 0.75);
  EXPECT_DOUBLE_EQ(t.frames[2].y, 0.0);
  EXPECT_EQ(t.frames[2].line, 4);
  // Line 3: "30,"cyclist",2.00,12,10.00".
  EXPECT_EQ(t.frames[1].id, 12);
  EXPECT_EQ(t.frames[1].frame, 30);
  EXPECT_DOUBLE_EQ(t.frames[1].x, 10.0);
  EXPECT_DOUBLE_EQ(t.frames[1].y, 2.0);
}

TEST(TrajectoryCsv, TimeColumnInSeconds) {
  const TrackTable t = troupe::crowd::parse_trajectory_csv(read("valid_header_seconds.csv"), "s.csv");
  EXPECT_EQ(t.columns, "track_id,t,x,y");
  EXPECT_TRUE(t.frames.empty());
  ASSERT_EQ(t.timed.size(), 12u);
  EXPECT_EQ(t.timed[0].id, 3);
  EXPECT_DOUBLE_EQ(t.timed[0].t, 0.0);
  EXPECT_DOUBLE_EQ(t.timed[0].x, 1.0);
  EXPECT_DOUBLE_EQ(t.timed[0].y, -1.0);
  EXPECT_EQ(t.timed[0].line, 3);  // after a comment and the header
  EXPECT_EQ(t.timed[7].id, 4);
  EXPECT_DOUBLE_EQ(t.timed[7].t, 1.0);
  EXPECT_DOUBLE_EQ(t.timed[11].t, 3.0);
  EXPECT_DOUBLE_EQ(t.timed[11].y, 2.4);
}

TEST(TrajectoryCsv, WithoutAHeaderTheColumnsAreIdFrameXY) {
  const TrackTable t = troupe::crowd::parse_trajectory_csv(read("valid_headerless.csv"), "n.csv");
  EXPECT_EQ(t.columns, "");
  ASSERT_EQ(t.frames.size(), 12u);
  EXPECT_EQ(t.frames[7].id, 2);
  EXPECT_EQ(t.frames[7].frame, 15);
  EXPECT_DOUBLE_EQ(t.frames[7].x, 0.0);
  EXPECT_DOUBLE_EQ(t.frames[7].y, 4.6);
  // A header that names the same columns reads the same rows.
  const TrackTable h = troupe::crowd::parse_trajectory_csv("ID,Frame,X,Y\n" + read("valid_headerless.csv"), "h.csv");
  ASSERT_EQ(h.frames.size(), 12u);
  EXPECT_EQ(h.frames[7].frame, 15);
  EXPECT_DOUBLE_EQ(h.frames[7].y, 4.6);
  // And in another order it reads them by name, not by position.
  const TrackTable r = troupe::crowd::parse_trajectory_csv("frame,id,y,x\n15,2,4.6,0\n", "r.csv");
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].id, 2);
  EXPECT_EQ(r.frames[0].frame, 15);
  EXPECT_DOUBLE_EQ(r.frames[0].x, 0.0);
  EXPECT_DOUBLE_EQ(r.frames[0].y, 4.6);
}

TEST(Homography, ReadsTheMatrixAndMapsPixelsToMetres) {
  const auto H = troupe::crowd::read_homography_file(corpus("valid_pixels_H.txt"));
  EXPECT_DOUBLE_EQ(H.h[0][0], 0.01);
  EXPECT_DOUBLE_EQ(H.h[1][1], 0.01);
  EXPECT_DOUBLE_EQ(H.h[2][0], 0.001);
  EXPECT_DOUBLE_EQ(H.h[2][2], 1.0);
  EXPECT_DOUBLE_EQ(H.h[0][2], 0.0);
  // [X Y W] = H [u v 1]: (250, 100) → (2.5, 1, 1.25) → (2, 0.8); the same for
  // points stamped with seconds.
  TrackTable t;
  t.frames = {{1, 0, 250, 100, 1}, {1, 10, 400, 140, 2}};
  troupe::crowd::apply_homography(H, t, "p.txt");
  EXPECT_DOUBLE_EQ(t.frames[0].x, 2.0);
  EXPECT_DOUBLE_EQ(t.frames[0].y, 0.8);
  EXPECT_NEAR(t.frames[1].x, 4.0 / 1.4, 1e-15);
  EXPECT_NEAR(t.frames[1].y, 1.0, 1e-15);
  TrackTable s;
  s.timed = {{1, 0.5, 1000, 100, 7}};
  troupe::crowd::apply_homography(H, s, "s.csv");
  EXPECT_DOUBLE_EQ(s.timed[0].x, 5.0);
  EXPECT_DOUBLE_EQ(s.timed[0].y, 0.5);
  EXPECT_DOUBLE_EQ(s.timed[0].t, 0.5);
  // Scale does not matter, a whole-file problem has no line.
  EXPECT_NO_THROW(troupe::crowd::parse_homography("1e-300 0 0\n0 1e-300 0\n0 0 1e-300\n", "tiny.txt"));
  EXPECT_NO_THROW(troupe::crowd::parse_homography("1e300 0 0\n0 1e300 0\n0 0 1e300\n", "huge.txt"));
}

// ---------------------------------------------------------------- malformed files

enum class Via { Import, ImportThroughPixelsH, HomographyOfPixels };

struct Case {
  const char* file;
  Via via;
  long line;           // 0: the error is about the whole file
  std::string detail;  // the whole message after "file:line: "
};

const std::string kKnown = troupe::crowd::kTrajectoryFormatsKnown;
const std::string kFits = "no known trajectory format fits: expected " + kKnown + ", got ";
const std::string kNoHeader = " (frame id x y text has no header line; a CSV file can have one)";
const std::string kFourValues = "expected 4 values separated by spaces or tabs (frame pedestrian_id x y), got ";
const std::string kIdNames =
    "id column (one of id, ped_id, pedestrian, pedestrian_id, person_id, agent, agent_id, "
    "track_id, object_id)";
const std::string kTimeNames =
    "frame column (frame, frame_id, frame_number, frame_num: frame numbers) or time "
    "column (t, time, time_s, timestamp: seconds)";
const std::string kMatched = "; names are matched in any case and order, other columns are ignored";
const std::string kSingular = "is singular (determinant 0): it maps the image onto a line, not onto the ground";

const Case kCases[] = {
    {"text_too_few_columns.txt", Via::Import, 3, kFourValues + "3"},
    {"text_obsmat_line_later.txt", Via::Import, 2, kFourValues + "8"},
    {"text_non_numeric.txt", Via::Import, 2, "expected a number for x, got 'abc'"},
    {"text_question_marks.txt", Via::Import, 3, "expected a number for x, got '?'"},
    {"text_fractional_frame.txt", Via::Import, 2, "expected a whole number for frame, got '10.5'"},
    {"text_fractional_id.txt", Via::Import, 2, "expected a whole number for pedestrian id, got '2.5'"},
    {"text_nan.txt", Via::Import, 1, "expected a number for y, got 'nan'"},
    {"text_header_line.txt", Via::Import, 1, "expected a number for frame, got 'frame'" + kNoHeader},
    {"text_overflow.txt", Via::Import, 1, "expected a number for x, got '1e400'"},
    {"csv_header_no_id.csv", Via::Import, 1, "the header 'frame,x,y' names no " + kIdNames + kMatched},
    {"csv_header_no_time.csv", Via::Import, 1, "the header 'Pedestrian,X,Y,speed' names no " + kTimeNames + kMatched},
    {"csv_header_nothing_known.csv", Via::Import, 1,
     "the header 'name,kind' names no " + kIdNames + ", no " + kTimeNames +
         ", no x column (x, pos_x, position_x), no y column (y, pos_y, position_y)" + kMatched},
    {"csv_header_two_x.csv", Via::Import, 1, "the header names two x columns, 'x' (column 3) and 'pos_x' (column 5)"},
    {"csv_header_row_short.csv", Via::Import, 3,
     "expected 5 comma-separated fields as the header on line 1 has, got 4"},
    {"csv_header_bad_time.csv", Via::Import, 3,
     "expected a finite number for time (column 'time') of seconds, got 'abc'"},
    {"csv_header_empty_field.csv", Via::Import, 3,
     "expected a finite number for x (column 'pos_x'), got an empty field"},
    {"csv_header_only.csv", Via::Import, 0, "no trajectory rows below the header on line 1"},
    {"csv_header_fractional_frame.csv", Via::Import, 3, "expected a whole number for frame, got '2.5'"},
    {"csv_header_text_id.csv", Via::Import, 2, "expected a finite number for id (column 'id'), got 'p1'"},
    {"csv_noheader_five_fields.csv", Via::Import, 1, "expected 4 comma-separated fields id,frame,x,y, got 5"},
    {"csv_noheader_three_fields.csv", Via::Import, 2, "expected 4 comma-separated fields id,frame,x,y, got 3"},
    {"unknown_three_fields.txt", Via::Import, 2, kFits + "'1 2 3' (3 fields)"},
    {"unknown_words.txt", Via::Import, 1, kFits + "'hello world' (2 fields)"},
    {"unknown_binary.txt", Via::Import, 1,
     kFits +
         "'\\x01\\x02\\x03 \\x7f\\xff binary\\x09junk\\x00 that goes on and on for longer than sixt...' (16 fields)"},
    {"only_comments.txt", Via::Import, 0, "no trajectory data (the file has only blank lines and # comments)"},
    {"empty.txt", Via::Import, 0, "no trajectory data (the file is empty)"},
    {"pixels_beyond_horizon.txt", Via::ImportThroughPixelsH, 3,
     "position (-1500, 50) is on or beyond the horizon of the homography @H@ (W = -0.5, the file's first position "
     "has W = 1.1): not a point on the ground; is it in pixels of that camera?"},
    {"H_two_rows.txt", Via::HomographyOfPixels, 0, "expected 3 rows of 3 numbers (a 3×3 homography), got 2 rows"},
    {"H_empty.txt", Via::HomographyOfPixels, 0, "expected 3 rows of 3 numbers (a 3×3 homography), got 0 rows"},
    {"H_four_rows.txt", Via::HomographyOfPixels, 4,
     "expected 3 rows of the 3×3 homography (rows on lines 1, 2, 3), got a 4th"},
    {"H_short_row.txt", Via::HomographyOfPixels, 2,
     "expected 3 numbers separated by spaces or tabs (row 2 of the 3×3 homography), got 2"},
    {"H_commas.txt", Via::HomographyOfPixels, 1,
     "expected 3 numbers separated by spaces or tabs (row 1 of the 3×3 homography), got 1 (commas do not separate "
     "them)"},
    {"H_non_numeric.txt", Via::HomographyOfPixels, 2, "expected a number for H[2][3] (row 2, column 3), got 'x'"},
    {"H_nan.txt", Via::HomographyOfPixels, 3, "expected a number for H[3][2] (row 3, column 2), got 'nan'"},
    {"H_singular.txt", Via::HomographyOfPixels, 0, "the homography (rows on lines 2, 3, 4) " + kSingular},
    {"H_zero.txt", Via::HomographyOfPixels, 0, "the homography (rows on lines 1, 2, 3) " + kSingular},
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class MalformedTrajectoryFiles : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedTrajectoryFiles, IsAParseErrorNamingFileLineAndExpectation) {
  const Case& c = GetParam();
  const std::string path = corpus(c.file);
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path;
  troupe::crowd::ImportOptions o;
  std::string trajectory = path, at_fault = path;
  if (c.via == Via::ImportThroughPixelsH) o.homography_path = corpus("valid_pixels_H.txt");
  if (c.via == Via::HomographyOfPixels) {
    trajectory = corpus("valid_pixels.txt");
    o.homography_path = path;
  }
  try {
    const auto scene = troupe::crowd::import_trajectories(trajectory, o);
    FAIL() << path << ": imported " << scene.characters.size() << " characters, expected a ParseError";
  } catch (const troupe::base::ParseError& e) {
    std::string detail = c.detail;
    if (const auto at = detail.find("@H@"); at != std::string::npos) detail.replace(at, 3, o.homography_path);
    EXPECT_EQ(e.file(), at_fault);
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.detail(), detail);
    const std::string prefix = c.line > 0 ? at_fault + ":" + std::to_string(c.line) + ": " : at_fault + ": ";
    EXPECT_EQ(std::string(e.what()), prefix + detail);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedTrajectoryFiles, ::testing::ValuesIn(kCases),
                         troupe::test::corpus_case_name<Case>);

TEST(MalformedTrajectoryFilesCorpus, EveryMalformedFileHasAnExpectation) {
  std::set<std::string> in_table;
  for (const Case& c : kCases) EXPECT_TRUE(in_table.insert(c.file).second) << "listed twice: " << c.file;
  int valid = 0;
  for (const auto& e : std::filesystem::directory_iterator(troupe::test::corpus_dir() + "/trajectories")) {
    const std::string f = e.path().filename().string();
    if (f.rfind("valid_", 0) == 0) {
      ++valid;
      continue;
    }
    EXPECT_TRUE(in_table.count(f)) << "no expectation for trajectories/" << f;
  }
  EXPECT_EQ(valid, 7);
}

// ---------------------------------------------------------------- truncations and byte flips

// The readers on every prefix and on a few thousand byte flips of the valid
// files: each parses or fails with a well-formed ParseError on a line of
// the text.
TEST(MalformedTrajectoryFilesFuzz, TruncationsAndByteFlipsFailCleanly) {
  const std::string files[] = {"valid_social_gan.txt", "valid_header_frames.csv", "valid_header_seconds.csv",
                               "valid_headerless.csv", "valid_pixels_H.txt"};
  auto check = [](const std::string& text, bool homography, const std::string& context) {
    try {
      if (homography) {
        const auto H = troupe::crowd::parse_homography(text, "fuzz.txt");
        TrackTable t;
        t.frames = {{1, 0, 250, 100, 1}, {1, 10, -3000, 7, 2}};
        troupe::crowd::apply_homography(H, t, "p.txt");
        for (const auto& p : t.frames) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << context;
        return;
      }
      const std::string format = troupe::crowd::detect_trajectory_format(text, "fuzz.txt");
      const TrackTable t = format == "csv"      ? troupe::crowd::parse_trajectory_csv(text, "fuzz.txt")
                           : format == "obsmat" ? TrackTable{}
                                                : troupe::crowd::parse_frame_id_xy(text, "fuzz.txt");
      for (const auto& p : t.frames) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << context;
      for (const auto& p : t.timed) EXPECT_TRUE(std::isfinite(p.t) && std::isfinite(p.x)) << context;
    } catch (const troupe::base::ParseError& e) {
      const long lines = 1 + static_cast<long>(std::count(text.begin(), text.end(), '\n'));
      EXPECT_GE(e.line(), 0) << context;
      EXPECT_LE(e.line(), lines) << context << ": " << e.what();
      EXPECT_TRUE(e.file() == "fuzz.txt" || e.file() == "p.txt") << context;
      EXPECT_FALSE(e.detail().empty()) << context;
    } catch (const std::exception& e) {
      ADD_FAILURE() << context << ": an exception that is not a ParseError: " << e.what();
    }
  };
  std::mt19937 rng(7);
  for (const std::string& f : files) {
    const std::string text = read(f);
    const bool homography = f == "valid_pixels_H.txt";
    for (std::size_t k = 0; k <= text.size(); ++k)
      check(text.substr(0, k), homography, f + " cut " + std::to_string(k));
    for (int i = 0; i < 600; ++i) {
      std::string t = text;
      for (int k = 0, n = 1 + static_cast<int>(rng() % 3); k < n; ++k)
        t[rng() % t.size()] = static_cast<char>(rng() % 256);
      check(t, homography, f + " flip #" + std::to_string(i));
      if (::testing::Test::HasFailure()) return;
    }
  }
}

}  // namespace
