// tests/test_util.h's summary.json lookups: by path, strictly inside a section, and
// failing the test when a key is missing.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/test_util.h"

namespace {

using cablesim::testing::summary_number;

const std::string kSummary = R"({
  "tracking": {"position_error_m": {"initial": 11.5, "t5": 0.08}, "max_speed_vertical": 4.1},
  "constraints": {"tension_min_N": 6.7, "slack_events": 0, "violated": {"tension": false, "s_z": true}},
  "nmpc": {"solves": 2001, "time_ms": {"median": null}, "status_counts": {"success": 2001}, "fallbacks": 0}
})";

TEST(SummaryLookup, ByPath) {
  EXPECT_EQ(summary_number(kSummary, "tracking.position_error_m.t5"), 0.08);
  EXPECT_EQ(summary_number(kSummary, "nmpc.status_counts.success"), 2001);
  EXPECT_TRUE(std::isnan(summary_number(kSummary, "nmpc.time_ms.median")));
  EXPECT_EQ(summary_number(kSummary, "constraints.violated.tension"), 0);
  EXPECT_EQ(summary_number(kSummary, "constraints.violated.s_z"), 1);
}

TEST(SummaryLookup, BySectionAtAnyDepth) {
  EXPECT_EQ(summary_number(kSummary, "position_error_m", "initial"), 11.5);
  EXPECT_EQ(summary_number(kSummary, "status_counts", "success"), 2001);
  EXPECT_EQ(summary_number(kSummary, "constraints", "slack_events"), 0);
}

TEST(SummaryLookup, AMissingKeyFailsAndIsNotReadFromALaterSection) {
  double v = 0;
  // "fallbacks" is in nmpc, after constraints: a text search would find it there
  EXPECT_NONFATAL_FAILURE(v = summary_number(kSummary, "constraints", "fallbacks"),
                          "no key constraints.fallbacks");
  EXPECT_TRUE(std::isnan(v));
  EXPECT_NONFATAL_FAILURE(v = summary_number(kSummary, "tracking.position_error_m.t10"),
                          "no key tracking.position_error_m.t10");
  EXPECT_NONFATAL_FAILURE(summary_number(kSummary, "no_such_section", "t5"), "no object no_such_section");
  EXPECT_NONFATAL_FAILURE(summary_number(kSummary, "tracking", "position_error_m"), "is not a number");
  EXPECT_NONFATAL_FAILURE(summary_number("{\"a\": 1,}", "a"), "does not parse");
}

}  // namespace
