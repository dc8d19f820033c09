// included before every C++ source of a native build (CMakeLists.txt):
// with AVX-512, gcc 12 reports false positives inside its own intrinsics
// (the self-initialised vectors of avx512fintrin.h, as uninitialised, once
// Eigen's wide packets are inlined; fixed in gcc 13) and Eigen 3.4 unused
// variables in its AVX-512 bfloat16 packets. Eigen's core is included here
// first, with exactly those warnings off for its text only: the project's
// own code keeps every warning.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13 && defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wunused-variable"
#include <Eigen/Core>
#pragma GCC diagnostic pop
#endif
