// counts every heap allocation of the code linked statically into a test: our
// libraries and the Eigen and standard-library code they instantiate (malloc,
// calloc and realloc through the linker's --wrap, see cablesim_count_allocations
// in tests/CMakeLists.txt) and operator new. include it in exactly one source
// file of a test executable.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// the replaced operators pair malloc with free on purpose
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace cablesim::testing {
inline std::atomic<bool> g_counting{false};
inline std::atomic<long> g_allocations{0};

}  // namespace cablesim::testing

extern "C" {
void* __real_malloc(size_t n);
void* __real_calloc(size_t n, size_t s);
void* __real_realloc(void* p, size_t n);
void* __wrap_malloc(size_t n) {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  return __real_malloc(n);
}
void* __wrap_calloc(size_t n, size_t s) {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, size_t n) {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  return __real_realloc(p, n);
}
}

void* operator new(size_t n) {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  if (void* p = __real_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
