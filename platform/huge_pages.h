// huge pages for the memory of a control loop. the NMPC's horizon is many
// small allocations spread over megabytes (about 210 KB per node interval at
// 10 UAVs); in 4 KiB pages a sweep over the stages needs a new TLB entry
// every few cache lines, in 2 MiB pages a few entries cover the horizon.
// linux only: transparent huge pages, madvise MADV_HUGEPAGE and MADV_COLLAPSE
// (Linux 6.1 and later).
#pragma once

#include <cstddef>

namespace cablesim::platform {

enum class HugePageStatus {
  done,          // every eligible range is now in 2 MiB pages
  partial,       // some ranges could not be collapsed (e.g. no free huge page)
  advised_only,  // nothing collapsed (a kernel before 6.1, without
                 // MADV_COLLAPSE, or nothing resident): the ranges are only
                 // marked, the kernel's khugepaged collapses them later
  unsupported,   // transparent huge pages are off ("never") or absent
};
const char* to_string(HugePageStatus s);

struct HugePageReport {
  HugePageStatus status = HugePageStatus::unsupported;
  // bytes: the 2 MiB-aligned parts of the process's anonymous writable
  // mappings (eligible) and those collapsed by this call (resident ones),
  // and the count of 2 MiB ranges that failed (no free huge page, ...)
  std::size_t eligible_bytes = 0;
  std::size_t collapsed_bytes = 0;
  int failed_ranges = 0;
  // bytes of the process's resident anonymous memory after the call, and of
  // it in huge pages (/proc/self/smaps_rollup: Anonymous, AnonHugePages)
  std::size_t anonymous_bytes = 0;
  std::size_t huge_bytes = 0;
};

// configuration time only (reads /proc, allocates a little; never throws):
// marks the process's anonymous writable mappings (heap and mmap, not the
// stacks) for transparent huge pages and collapses what is already resident
// into them. contents and addresses do not change, nor any result computed
// from them: call it once the loop's memory is allocated.
HugePageReport use_huge_pages();

// bytes in huge pages of the mappings that overlap [p, p + n)
// (/proc/self/smaps AnonHugePages; a mapping counts whole)
std::size_t huge_bytes_in(const void* p, std::size_t n);

}  // namespace cablesim::platform
