// skipped NMPC updates: the rate of the seeded draws.
#include <gtest/gtest.h>

#include <cmath>

#include "disturbances/computation.h"

using namespace cablesim;

TEST(Computation, SkippedUpdatesHaveTheirProbability) {
  for (const double p : {0.05, 0.3, 0.7}) {
    disturbances::UpdateSkips skips(p, 3);
    const long n = 200000;
    long count = 0;
    for (long k = 0; k < n; ++k) count += skips.skip();
    EXPECT_EQ(count, skips.skipped());
    const double rate = double(count) / n;
    EXPECT_NEAR(rate, p, 4 * std::sqrt(p * (1 - p) / n)) << p;
    std::printf("skip probability %.2f: skipped %.4f of %ld updates\n", p, rate, n);
  }
  disturbances::UpdateSkips never(0.0, 3);
  for (int k = 0; k < 1000; ++k) EXPECT_FALSE(never.skip());
  // seeded
  disturbances::UpdateSkips a(0.5, 8), b(0.5, 8), c(0.5, 9);
  int same = 0, differ = 0;
  for (int k = 0; k < 200; ++k) {
    const bool x = a.skip(), y = b.skip(), z = c.skip();
    EXPECT_EQ(x, y);
    same += x == z;
    differ += x != z;
  }
  EXPECT_GT(differ, 50);
}
