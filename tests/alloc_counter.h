// counts every heap allocation of a test's process: malloc, calloc and
// realloc are replaced by the test executable's own (which count, then call
// glibc's), so our libraries, the Eigen and standard-library code they
// instantiate, the static libraries they link (libxsmm's code generation)
// and the shared ones (MuJoCo) are all counted; and operator new. include it
// in exactly one source file of a test executable.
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

// glibc's allocator, which the replacements call
extern "C" {
void* __libc_malloc(size_t n) noexcept;
void* __libc_calloc(size_t n, size_t s) noexcept;
void* __libc_realloc(void* p, size_t n) noexcept;
void* malloc(size_t n) noexcept {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t s) noexcept {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  return __libc_calloc(n, s);
}
void* realloc(void* p, size_t n) noexcept {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  return __libc_realloc(p, n);
}
}

void* operator new(size_t n) {
  if (cablesim::testing::g_counting) ++cablesim::testing::g_allocations;
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
