// The experiments' typed table (perf/experiments/table.h): its CSV, JSON
// and terminal renderings, and the rows it refuses; and the query timing's
// median and mean (perf/query_timing.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "perf/experiments/table.h"
#include "perf/query_timing.h"

using namespace troupe::perf;
using namespace troupe::perf::experiments;

namespace {

Table sample() {
  Table t;
  t.file = "sample.csv";
  t.columns = {{"mjae_deg", "°", Format::fixed, 4, true},
               {"frames", "frames", Format::integer, 0, true},
               {"sigma_scale", "", Format::general},
               {"weights", "", Format::text}};
  t.add({"a, quoted", {6.66666, 12LL, 1.0, std::string("p=1,q=1")}});
  t.add({"b", {2.0, 3LL, Cell{}, std::string("q=1")}});
  return t;
}

}  // namespace

TEST(ExperimentTable, CsvRoundsRealsAndQuotesFields) {
  EXPECT_EQ(to_csv(sample()),
            "label,mjae_deg,frames,sigma_scale,weights\n"
            "\"a, quoted\",6.6667,12,1,\"p=1,q=1\"\n"
            "b,2.0000,3,,q=1\n");
}

TEST(ExperimentTable, JsonHoldsTheCsvDigits) {
  const auto j = to_json_rows(sample());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].at("label"), "a, quoted");
  EXPECT_DOUBLE_EQ(j[0].at("mjae_deg").get<double>(), 6.6667);
  EXPECT_TRUE(j[0].at("frames").is_number_integer());
  EXPECT_TRUE(j[0].at("sigma_scale").is_number_integer()) << "a %g real without a point is whole, as in the CSV";
  EXPECT_TRUE(j[1].at("sigma_scale").is_null());
  EXPECT_EQ(j[1].at("weights"), "q=1");
  EXPECT_EQ(j[1].at("mjae_deg").dump(), "2.0");
}

TEST(ExperimentTable, TerminalShowsTheSummaryColumns) {
  EXPECT_EQ(to_terminal(sample()),
            "label     mjae_deg   frames\n"
            "a, quoted   6.6667       12\n"
            "b           2.0000        3\n");
}

TEST(ExperimentTable, AccessorsAndRefusals) {
  Table t = sample();
  EXPECT_DOUBLE_EQ(t.real(0, "mjae_deg"), 6.66666);
  EXPECT_DOUBLE_EQ(t.rounded(t.rows[0], "mjae_deg"), 6.6667);
  EXPECT_EQ(t.field(1, "frames"), "3");
  EXPECT_EQ(t.find("b"), &t.rows[1]);
  EXPECT_EQ(t.find("c"), nullptr);
  EXPECT_THROW(t.column("nope"), std::exception);
  EXPECT_THROW(t.add({"short", {1.0}}), std::exception);
  EXPECT_THROW(t.add({"nan", {std::numeric_limits<double>::quiet_NaN(), 1LL, 1.0, std::string()}}), std::exception);
  EXPECT_EQ(t.rows.size(), 2u);
}

TEST(QueryTiming, MedianIsTheMidpointOfTheMiddleTimes) {
  EXPECT_DOUBLE_EQ(timing_of({3, 1, 2}).median, 2);
  EXPECT_DOUBLE_EQ(timing_of({4, 1, 3, 2}).median, 2.5);
  EXPECT_DOUBLE_EQ(timing_of({4, 1, 3, 2}).mean, 2.5);
  EXPECT_EQ(timing_of({}).median, 0);
}
