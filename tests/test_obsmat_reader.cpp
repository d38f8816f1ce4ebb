// The ETH/UCY trajectory readers (obsmat.txt, groups.txt) on malformed and
// valid input: every file of tests/data/malformed_obsmat named obsmat_* or
// groups_* must be a ParseError naming the file, the 1-based line (0 when
// the whole file is at fault) and what was expected; the valid_* files must
// parse to the values written in them. Truncations and byte flips must never
// crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/obsmat.h"
#include "test_support.h"

using troupe::base::ParseError;
using troupe::crowd::Group;
using troupe::crowd::Observation;

namespace {

std::string corpus(const std::string& name) { return troupe::test::corpus_dir() + "/malformed_obsmat/" + name; }

enum class Reader { Obsmat, Groups };

struct Case {
  const char* file;
  Reader reader;
  long line;  // 0: the error is about the whole file
  const char* substring;
};

const Case kCases[] = {
    {"obsmat_too_few_columns.txt", Reader::Obsmat, 2,
     "expected 8 values (frame_number pedestrian_id pos_x pos_z pos_y v_x v_z v_y), got 7"},
    {"obsmat_too_many_columns.txt", Reader::Obsmat, 3, "expected 8 values (frame_number"},
    {"obsmat_non_numeric.txt", Reader::Obsmat, 3, "expected a number for pos_x, got 'abc'"},
    {"obsmat_nan.txt", Reader::Obsmat, 1, "expected a number for v_x, got 'nan'"},
    {"obsmat_plus_minus.txt", Reader::Obsmat, 2, "expected a number for pos_x, got '+-9.1255301e+00'"},
    {"obsmat_non_integer_frame.txt", Reader::Obsmat, 2,
     "expected a whole number for frame_number, got '7.8650000e+02'"},
    {"obsmat_non_integer_id.txt", Reader::Obsmat, 4, "expected a whole number for pedestrian_id, got '2.5000000e+00'"},
    {"obsmat_huge_id.txt", Reader::Obsmat, 1, "expected a whole number for pedestrian_id, got '1.0e+300'"},
    {"obsmat_empty.txt", Reader::Obsmat, 0, "no observations: expected lines of 8 numbers"},
    {"obsmat_only_whitespace.txt", Reader::Obsmat, 0, "no observations"},
    {"obsmat_crlf_error.txt", Reader::Obsmat, 3, "expected a number for pos_y, got '7.5.0'"},
    {"obsmat_binary_junk.txt", Reader::Obsmat, 1, "expected a number for frame_number"},
    {"groups_non_integer.txt", Reader::Groups, 2, "expected a whole-number pedestrian id, got '4.0'"},
    {"groups_non_numeric.txt", Reader::Groups, 3, "expected a whole-number pedestrian id, got 'three'"},
    {"groups_overflow.txt", Reader::Groups, 1, "got '99999999999999999999999'"},
    {"groups_plus_sign.txt", Reader::Groups, 1, "expected a whole-number pedestrian id, got '+2'"},
};

bool has_control_bytes(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c < 0x20 || c == 0x7f;
  });
}

// Test names show the file, not the bytes of the struct.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class MalformedTrajectories : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedTrajectories, IsAParseErrorNamingFileLineAndExpectation) {
  const Case& c = GetParam();
  const std::string path = corpus(c.file);
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path;
  try {
    if (c.reader == Reader::Obsmat) {
      const auto obs = troupe::crowd::read_obsmat_file(path);
      FAIL() << path << ": parsed " << obs.size() << " observations, expected a ParseError";
    } else {
      const auto groups = troupe::crowd::read_groups_file(path);
      FAIL() << path << ": parsed " << groups.size() << " groups, expected a ParseError";
    }
  } catch (const troupe::base::ParseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), c.line) << what;
    const std::string prefix = c.line > 0 ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
    EXPECT_EQ(what.substr(0, prefix.size()), prefix) << what;
    EXPECT_EQ(what, prefix + e.detail());
    EXPECT_NE(what.find(c.substring), std::string::npos)
        << "message: " << what << "\nexpected to contain: " << c.substring;
    EXPECT_FALSE(has_control_bytes(what)) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedTrajectories, ::testing::ValuesIn(kCases),
                         troupe::test::corpus_case_name<Case>);

TEST(MalformedTrajectoriesCorpus, EveryMalformedFileHasAnExpectation) {
  std::set<std::string> in_table;
  for (const Case& c : kCases) EXPECT_TRUE(in_table.insert(c.file).second) << "listed twice: " << c.file;
  for (const auto& e : std::filesystem::directory_iterator(troupe::test::corpus_dir() + "/malformed_obsmat")) {
    const std::string f = e.path().filename().string();
    if (f.rfind("valid_", 0) == 0) continue;
    EXPECT_TRUE(in_table.count(f)) << "no expectation for malformed_obsmat/" << f;
  }
}

TEST(MalformedTrajectoriesCorpus, MissingFileIsAParseErrorWithoutLine) {
  troupe::test::ScratchDir dir("obsmat-missing");
  const std::string path = dir.file("obsmat.txt");
  try {
    (void)troupe::crowd::read_obsmat_file(path);
    FAIL() << "expected a ParseError";
  } catch (const troupe::base::ParseError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.file(), path);
  }
  try {
    (void)troupe::crowd::read_groups_file(dir.path().string());
    FAIL() << "expected a ParseError";
  } catch (const troupe::base::ParseError& e) {
    EXPECT_EQ(e.line(), 0);
  }
}

TEST(ValidTrajectories, ObsmatValuesCrlfAndTrailingBlankLine) {
  const auto obs = troupe::crowd::read_obsmat_file(corpus("valid_observations.txt"));
  ASSERT_EQ(obs.size(), 4u);
  EXPECT_EQ(obs[0].frame, 780);
  EXPECT_EQ(obs[0].id, 1);
  // pos_x, pos_y (not pos_z) and v_x, v_y (not v_z).
  EXPECT_DOUBLE_EQ(obs[0].x, 8.4568443);
  EXPECT_DOUBLE_EQ(obs[0].y, 3.5880664);
  EXPECT_DOUBLE_EQ(obs[0].vx, 1.6717144);
  EXPECT_DOUBLE_EQ(obs[0].vy, 0.17629183);
  EXPECT_EQ(obs[1].frame, 786);
  EXPECT_DOUBLE_EQ(obs[1].x, 9.1255301);
  EXPECT_EQ(obs[2].frame, 786);
  EXPECT_EQ(obs[2].id, 2);
  EXPECT_DOUBLE_EQ(obs[2].x, -1.25);
  EXPECT_DOUBLE_EQ(obs[2].y, 7.5);
  EXPECT_DOUBLE_EQ(obs[2].vx, -0.5);
  EXPECT_DOUBLE_EQ(obs[2].vy, 0.25);
  EXPECT_EQ(obs[3].frame, 792);
}

TEST(ValidTrajectories, GroupsSkipBlankLinesAndAcceptTabs) {
  const auto groups = troupe::crowd::read_groups_file(corpus("valid_groups.txt"));
  EXPECT_EQ(groups, (std::vector<Group>{{1, 2}, {3, 4, 5}}));
  // A scene without groups is an empty file, not an error.
  EXPECT_TRUE(troupe::crowd::read_groups_file(corpus("valid_groups_empty.txt")).empty());
}

TEST(ValidTrajectories, ParsesFromMemoryWithTheGivenName) {
  const auto obs = troupe::crowd::parse_obsmat("1 2 3 4 5 6 7 8", "mem.txt");
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_EQ(obs[0].frame, 1);
  EXPECT_EQ(obs[0].id, 2);
  EXPECT_DOUBLE_EQ(obs[0].x, 3);
  EXPECT_DOUBLE_EQ(obs[0].y, 5);
  EXPECT_DOUBLE_EQ(obs[0].vx, 6);
  EXPECT_DOUBLE_EQ(obs[0].vy, 8);
  try {
    (void)troupe::crowd::parse_obsmat("1 2 3 4 5 6 7 8\n1 2 3\n", "mem.txt");
    FAIL() << "expected a ParseError";
  } catch (const troupe::base::ParseError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 10), "mem.txt:2:") << e.what();
  }
}

// Every prefix and a few thousand byte flips of the valid files either parse
// or fail with a well-formed ParseError.
TEST(MalformedTrajectoriesFuzz, TruncationsAndByteFlipsFailCleanly) {
  const std::string obsmat = troupe::base::read_file(corpus("valid_observations.txt"));
  const std::string groups = troupe::base::read_file(corpus("valid_groups.txt")) + "6 7 8 9\n10\n";
  auto check = [](const std::string& text, bool is_obsmat, const std::string& context) {
    try {
      if (is_obsmat) {
        for (const Observation& o : troupe::crowd::parse_obsmat(text, "fuzz.txt"))
          EXPECT_TRUE(std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.vx) && std::isfinite(o.vy))
              << context;
      } else {
        (void)troupe::crowd::parse_groups(text, "fuzz.txt");
      }
    } catch (const troupe::base::ParseError& e) {
      const long lines = 1 + static_cast<long>(std::count(text.begin(), text.end(), '\n'));
      EXPECT_GE(e.line(), 0) << context;
      EXPECT_LE(e.line(), lines) << context << ": " << e.what();
      EXPECT_EQ(e.file(), "fuzz.txt");
      EXPECT_FALSE(e.detail().empty()) << context;
    } catch (const std::exception& e) {
      ADD_FAILURE() << context << ": an exception that is not a ParseError: " << e.what();
    }
  };
  for (std::size_t k = 0; k <= obsmat.size(); ++k) check(obsmat.substr(0, k), true, "obsmat cut " + std::to_string(k));
  for (std::size_t k = 0; k <= groups.size(); ++k) check(groups.substr(0, k), false, "groups cut " + std::to_string(k));
  std::mt19937 rng(99);
  for (int i = 0; i < 3000; ++i) {
    const bool is_obsmat = i % 2 == 0;
    std::string text = is_obsmat ? obsmat : groups;
    for (int k = 0, n = 1 + static_cast<int>(rng() % 3); k < n; ++k)
      text[rng() % text.size()] = static_cast<char>(rng() % 256);
    check(text, is_obsmat, "flip #" + std::to_string(i));
    if (::testing::Test::HasFailure()) return;
  }
}

}  // namespace
