// generated product kernels: libxsmm's double-precision dispatch (alpha 1,
// beta 1, no transposes, no prefetch), or none in a build without it.
#include "controller/qp/ocp_qp_kernels.h"

#include <algorithm>

#ifdef CABLESIM_HAVE_XSMM
#include <libxsmm.h>
#endif

namespace cablesim::qp::detail {

bool GemmKernels::enabled() {
#ifdef CABLESIM_HAVE_XSMM
  // libxsmm generates code for the CPUs it knows: probed once, by a kernel
  static const bool can = [] {
    const double one = 1.0;
    const int flags = LIBXSMM_GEMM_FLAG_NONE, prefetch = LIBXSMM_GEMM_PREFETCH_NONE;
    return libxsmm_dmmdispatch(4, 4, 4, nullptr, nullptr, nullptr, &one, &one, &flags, &prefetch) != nullptr;
  }();
  return can;
#else
  return false;
#endif
}

const void* GemmKernels::find(const GemmShape& s) const {
  const auto it = std::find_if(made_.begin(), made_.end(), [&s](const auto& e) { return e.first == s; });
  return it == made_.end() ? nullptr : it->second;
}

const void* GemmKernels::make(const GemmShape& s) {
  if (const void* k = find(s)) return k;
  const void* k = nullptr;
#ifdef CABLESIM_HAVE_XSMM
  const double one = 1.0;
  const int flags = LIBXSMM_GEMM_FLAG_NONE, prefetch = LIBXSMM_GEMM_PREFETCH_NONE;
  const libxsmm_blasint lda = s.lda, ldb = s.ldb, ldc = s.ldc;
  const libxsmm_dmmfunction f =
      libxsmm_dmmdispatch(s.m, s.n, s.k, &lda, &ldb, &ldc, &one, &one, &flags, &prefetch);
  k = reinterpret_cast<const void*>(f);
#endif
  if (k) made_.emplace_back(s, k);
  return k;
}

void gemm_run(const void* kernel, const double* a, const double* b, double* c) {
#ifdef CABLESIM_HAVE_XSMM
  reinterpret_cast<libxsmm_dmmfunction>(const_cast<void*>(kernel))(a, b, c);
#else
  (void)kernel, (void)a, (void)b, (void)c;
#endif
}

}  // namespace cablesim::qp::detail
