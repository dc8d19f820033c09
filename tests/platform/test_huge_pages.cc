#include <gtest/gtest.h>

#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "platform/huge_pages.h"

namespace cablesim::platform {
namespace {

std::string thp_setting() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  std::getline(f, s);
  return s;
}

// a resident 32 MiB buffer in 4 KiB pages ends up in huge pages, its contents
// unchanged; with transparent huge pages off nothing is claimed
TEST(HugePages, CollapseAResidentBufferKeepingItsContents) {
  std::vector<double> buf(std::size_t{4} << 20);
  std::iota(buf.begin(), buf.end(), 0.5);
  const std::size_t bytes = sizeof(double) * buf.size();
  const double sum = std::accumulate(buf.begin(), buf.end(), 0.0);
  const std::size_t before = huge_bytes_in(buf.data(), bytes);

  const HugePageReport r = use_huge_pages();
  const std::string thp = thp_setting();
  if (thp.empty() || thp.find("[never]") != std::string::npos) {
    EXPECT_EQ(r.status, HugePageStatus::unsupported);
    EXPECT_EQ(r.collapsed_bytes, 0u);
    return;
  }
  if (r.status == HugePageStatus::advised_only) GTEST_SKIP() << "kernel without MADV_COLLAPSE";
  // partial: a range elsewhere in the process without a free huge page
  EXPECT_TRUE(r.status == HugePageStatus::done || r.status == HugePageStatus::partial)
      << to_string(r.status) << ", " << r.failed_ranges << " ranges failed";
  // the buffer's aligned part: at least 15 of its 16 huge pages
  const std::size_t after = huge_bytes_in(buf.data(), bytes);
  EXPECT_GE(after, std::size_t{30} << 20) << "before: " << before;
  EXPECT_GE(r.collapsed_bytes, std::size_t{30} << 20);
  EXPECT_GE(r.eligible_bytes, r.collapsed_bytes);
  EXPECT_GE(r.huge_bytes, after);
  EXPECT_GE(r.anonymous_bytes, r.huge_bytes);
  EXPECT_EQ(std::accumulate(buf.begin(), buf.end(), 0.0), sum);
}

TEST(HugePages, NoMappingOverlapsTheNullPage) { EXPECT_EQ(huge_bytes_in(nullptr, 4096), 0u); }

}  // namespace
}  // namespace cablesim::platform
