// products of small column-major blocks by machine code generated for their
// shapes (libxsmm, in a native build that finds it; see CMakeLists.txt):
// the Riccati step's matrix products, about twice as fast as Eigen's at the
// NMPC's sizes, and the blocks' products with vectors
// (docs/speed.md). internal, not part of the interface.
#pragma once

#include <utility>
#include <vector>

namespace cablesim::qp::detail {

// the shape of c += a b: c is m x n, a m x k, b k x n, each column-major
// with its leading dimension (the distance between its columns, in doubles)
struct GemmShape {
  int m = 0, n = 0, k = 0, lda = 0, ldb = 0, ldc = 0;
  bool operator==(const GemmShape&) const = default;
};

// a solver's kernels: made at configuration time (code generation
// allocates), found by the loads (nothing allocated), run in the loop
class GemmKernels {
 public:
  // whether this build generates kernels for this CPU (else make() and
  // find() give none). the first call probes (configuration time: the
  // solver's constructor calls it)
  static bool enabled();
  // the kernel of shape s, generated if new; nullptr where none can be made
  const void* make(const GemmShape& s);
  // the kernel of shape s if make() made it, else nullptr
  const void* find(const GemmShape& s) const;

 private:
  std::vector<std::pair<GemmShape, const void*>> made_;
};

// c += a b by kernel, made for the shape of the operands
void gemm_run(const void* kernel, const double* a, const double* b, double* c);

}  // namespace cablesim::qp::detail
