// see huge_pages.h
#include "platform/huge_pages.h"

#include <sys/mman.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#ifndef MADV_COLLAPSE
#define MADV_COLLAPSE 25  // linux/mman.h of 6.1; older C libraries lack it
#endif

namespace cablesim::platform {

namespace {

constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;

struct Range {
  std::uintptr_t begin, end;
};

// the 2 MiB-aligned parts of the anonymous private writable mappings: the
// heap and unnamed mappings, not the stacks or file mappings. read before
// any advice: the advice splits mappings, and /proc/self/maps with them
std::vector<Range> eligible_ranges() {
  std::vector<Range> out;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    unsigned long b = 0, e = 0, ino = 0, off = 0;
    char perm[5] = {}, dev[32] = {};
    int name_at = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx %4s %lx %31s %lu %n", &b, &e, perm, &off, dev, &ino, &name_at) < 6)
      continue;
    if (std::strcmp(perm, "rw-p") != 0 || ino != 0) continue;
    const std::string name = name_at > 0 ? line.substr(name_at) : "";
    if (!name.empty() && name != "[heap]") continue;
    const std::uintptr_t lo = (b + kHuge - 1) & ~(kHuge - 1), hi = e & ~(kHuge - 1);
    if (hi > lo) out.push_back({lo, hi});
  }
  return out;
}

// the value in kB of a "Key:   N kB" line of a /proc file, in bytes
std::size_t kb_field(const std::string& line, const char* key) {
  const std::size_t n = std::strlen(key);
  if (line.compare(0, n, key) != 0) return 0;
  return std::strtoul(line.c_str() + n, nullptr, 10) * 1024;
}

bool thp_enabled() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  return std::getline(f, s) && s.find("[never]") == std::string::npos;
}

}  // namespace

const char* to_string(HugePageStatus s) {
  switch (s) {
    case HugePageStatus::done: return "done";
    case HugePageStatus::partial: return "partial";
    case HugePageStatus::advised_only: return "advised_only";
    case HugePageStatus::unsupported: return "unsupported";
  }
  return "?";
}

HugePageReport use_huge_pages() {
  HugePageReport r;
  if (!thp_enabled()) return r;
  bool refused_all = true;  // every collapse gave EINVAL
  for (const Range& g : eligible_ranges()) {
    r.eligible_bytes += g.end - g.begin;
    // later faults in the range get huge pages, and khugepaged keeps it so
    if (madvise(reinterpret_cast<void*>(g.begin), g.end - g.begin, MADV_HUGEPAGE) != 0) {
      ++r.failed_ranges;
      continue;
    }
    // the pages resident now, 2 MiB at a time: EINVAL is a range with no
    // page to collapse, or a kernel without MADV_COLLAPSE if every range
    // gives it
    for (std::uintptr_t at = g.begin; at < g.end; at += kHuge) {
      if (madvise(reinterpret_cast<void*>(at), kHuge, MADV_COLLAPSE) == 0) {
        r.collapsed_bytes += kHuge;
        refused_all = false;
      } else if (errno != EINVAL) {
        ++r.failed_ranges;
        refused_all = false;
      }
    }
  }
  r.status = refused_all           ? HugePageStatus::advised_only
             : r.failed_ranges > 0 ? HugePageStatus::partial
                                   : HugePageStatus::done;
  std::ifstream roll("/proc/self/smaps_rollup");
  std::string line;
  while (std::getline(roll, line)) {
    r.anonymous_bytes += kb_field(line, "Anonymous:");
    r.huge_bytes += kb_field(line, "AnonHugePages:");
  }
  return r;
}

std::size_t huge_bytes_in(const void* p, std::size_t n) {
  const auto lo = reinterpret_cast<std::uintptr_t>(p), hi = lo + n;
  std::size_t total = 0;
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    // a mapping's header line starts with its range, each of its fields
    // with a key ending in ':'
    const std::size_t sp = line.find(' ');
    if (sp != std::string::npos && sp > 0 && line[sp - 1] != ':') {
      unsigned long b = 0, e = 0;
      inside = std::sscanf(line.c_str(), "%lx-%lx", &b, &e) == 2 && b < hi && e > lo;
    } else if (inside) {
      total += kb_field(line, "AnonHugePages:");
    }
  }
  return total;
}

}  // namespace cablesim::platform
