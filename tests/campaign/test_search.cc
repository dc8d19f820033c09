// the falsifier's search on toy margin functions (no simulation): it must
// find a small violating region that plain random sampling misses.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "campaign/search.h"

namespace cablesim::campaign {
namespace {

double sq(double v) { return v * v; }

// a margin over [0, 1]^3: positive except in a ball of radius ~0.097 around
// b, with a broad positive decoy dip around a
const std::vector<double> kA = {0.25, 0.3, 0.35}, kB = {0.8, 0.2, 0.7};
double toy_margin(const std::vector<double>& x) {
  double da = 0, db = 0;
  for (int d = 0; d < 3; ++d) {
    da += sq(x[d] - kA[d]);
    db += sq(x[d] - kB[d]);
  }
  return 1 - 0.6 * std::exp(-da / 0.02) - 1.6 * std::exp(-db / 0.02);
}
double distance_to_b(const std::vector<double>& x) {
  return std::sqrt(sq(x[0] - kB[0]) + sq(x[1] - kB[1]) + sq(x[2] - kB[2]));
}
const std::vector<double> kLo(3, 0.0), kHi(3, 1.0);

TEST(CampaignSearch, FindsTheViolatingRegionOfAToyMargin) {
  SearchOptions o;
  o.budget = 60;
  const SearchResult s = minimise(kLo, kHi, toy_margin, o);
  EXPECT_LE(s.evaluations(), o.budget);
  EXPECT_EQ(s.global_evaluations + s.local_evaluations, s.evaluations());
  EXPECT_GT(s.local_evaluations, 0);
  // violated, inside the known region, and refined towards its worst point (-0.6 at b)
  EXPECT_LT(s.value(), 0);
  EXPECT_LT(distance_to_b(s.history[s.best].x), 0.097);
  EXPECT_LT(s.value(), -0.55);
  // every evaluation is a distinct point in the box
  std::set<std::vector<double>> points;
  for (const auto& e : s.history) {
    points.insert(e.x);
    for (double v : e.x) {
      EXPECT_GE(v, 0);
      EXPECT_LE(v, 1);
    }
    EXPECT_DOUBLE_EQ(e.value, toy_margin(e.x));
  }
  EXPECT_EQ(static_cast<int>(points.size()), s.evaluations());
  // plain random sampling with as many evaluations stays outside the region
  const SearchResult r = random_search(kLo, kHi, toy_margin, s.evaluations(), 1);
  EXPECT_EQ(r.evaluations(), s.evaluations());
  EXPECT_GT(r.value(), 0);
  std::printf("toy margin: search %.4f after %d evaluations (%d global, %d local), random %.4f\n", s.value(),
              s.evaluations(), s.global_evaluations, s.local_evaluations, r.value());
}

TEST(CampaignSearch, IsDeterministic) {
  SearchOptions o;
  o.budget = 30;
  o.global = "GN_CRS2_LM";  // stochastic: seeded
  const SearchResult a = minimise(kLo, kHi, toy_margin, o), b = minimise(kLo, kHi, toy_margin, o);
  ASSERT_EQ(a.evaluations(), b.evaluations());
  for (int k = 0; k < a.evaluations(); ++k) EXPECT_EQ(a.history[k].x, b.history[k].x);
  const SearchResult r1 = random_search(kLo, kHi, toy_margin, 10, 4), r2 = random_search(kLo, kHi, toy_margin, 10, 4);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(r1.history[k].x, r2.history[k].x);
  EXPECT_NE(random_search(kLo, kHi, toy_margin, 1, 5).history[0].x, r1.history[0].x);
}

TEST(CampaignSearch, StopsBelowAThreshold) {
  SearchOptions o;
  o.budget = 200;
  o.stop_below = -0.1;
  const SearchResult s = minimise(kLo, kHi, toy_margin, o);
  ASSERT_GT(s.evaluations(), 0);
  EXPECT_LT(s.history.back().value, -0.1);
  for (int k = 0; k + 1 < s.evaluations(); ++k) EXPECT_GE(s.history[k].value, -0.1);
  EXPECT_LT(s.evaluations(), o.budget);
}

TEST(CampaignSearch, EveryAlgorithmReachesTheMinimumOfABowl) {
  const std::vector<double> lo = {-1, -1}, hi = {2, 2};
  const auto bowl = [](const std::vector<double>& x) { return sq(x[0] - 1.3) + sq(x[1] + 0.4) - 0.01; };
  for (const char* g : {"GN_DIRECT", "GN_DIRECT_L", "GN_DIRECT_L_RAND", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH"}) {
    for (const char* l : {"LN_SBPLX", "LN_NELDERMEAD", "LN_BOBYQA", "LN_COBYLA", "LN_NEWUOA_BOUND"}) {
      SearchOptions o;
      o.budget = 120;
      o.global = g;
      o.local = l;
      o.global_share = 0.5;
      const SearchResult s = minimise(lo, hi, bowl, o);
      EXPECT_LT(s.value(), 0) << g << " + " << l;
      EXPECT_LE(s.evaluations(), o.budget);
    }
  }
}

TEST(CampaignSearch, RejectsBadOptionsAndObjectives) {
  SearchOptions o;
  o.global = "LN_SBPLX";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = SearchOptions{};
  o.budget = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = SearchOptions{};
  o.global_share = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = SearchOptions{};
  EXPECT_THROW(minimise({0}, {0}, toy_margin, o), std::invalid_argument);
  EXPECT_THROW(minimise({0, 0}, {1}, toy_margin, o), std::invalid_argument);
  const auto nan = [](const std::vector<double>&) { return NAN; };
  EXPECT_THROW(minimise({0}, {1}, nan, o), std::runtime_error);
  int calls = 0;
  const auto failing = [&](const std::vector<double>&) -> double {
    if (++calls == 3) throw std::logic_error("simulation failed");
    return 1.0;
  };
  EXPECT_THROW(minimise({0}, {1}, failing, o), std::logic_error);
  EXPECT_EQ(calls, 3);
}

TEST(CampaignSearch, EndsWhenStopped) {
  std::atomic<bool> stop{false};
  int calls = 0;
  const auto f = [&](const std::vector<double>& x) {
    if (++calls == 5) stop = true;
    return toy_margin(x);
  };
  SearchOptions o;
  o.budget = 50;
  const SearchResult s = minimise(kLo, kHi, f, o, &stop);
  EXPECT_TRUE(s.stopped);
  EXPECT_EQ(s.evaluations(), 5);
  EXPECT_TRUE(random_search(kLo, kHi, toy_margin, 10, 1, &stop).stopped);
}

}  // namespace
}  // namespace cablesim::campaign
