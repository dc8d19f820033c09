// helpers shared by the solver's sources (internal, not part of the
// interface): configuration checks, norms, the step to the boundary, matrix
// products blocked for the stack, prefetches.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace cablesim::qp::detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

// throws std::invalid_argument("OcpQp: " + msg) unless ok (configuration only)
void require(bool ok, const std::string& msg);
// the same for a fixed message: no string is made unless it fails (the
// options' checks run in the loop when a caller changes them there)
inline void require(bool ok, const char* msg) {
  if (!ok) require(false, std::string(msg));
}

inline bool finite(double v) { return std::isfinite(v); }

template <class V>
double inf_norm(const V& v) {
  return v.size() == 0 ? 0.0 : v.template lpNorm<Eigen::Infinity>();
}

// max step in (0, amax] keeping v + a dv >= 0
inline double max_step(double v, double dv, double amax) { return dv < 0 ? std::min(amax, -v / dv) : amax; }

// matrix products cut into blocks of at most kBlk rows, columns and depth:
// Eigen's product kernels then keep their packing buffers (kBlk x kBlk at
// most) on the stack (below EIGEN_STACK_ALLOCATION_LIMIT) whatever the
// problem size, so solve() never reaches the heap. a dimension is cut into
// pieces of equal size (143 into 72 and 71, not 120 and 23): a thin
// remainder makes a product of Eigen's kernels slow
constexpr Eigen::Index kBlk = 120;
static_assert(kBlk * kBlk * sizeof(double) <= EIGEN_STACK_ALLOCATION_LIMIT, "packing buffers on the stack");

// the piece size that cuts n into equal pieces of at most kBlk
inline Eigen::Index piece(Eigen::Index n) {
  const Eigen::Index pieces = (n + kBlk - 1) / kBlk;
  return pieces <= 1 ? std::max<Eigen::Index>(n, 1) : (n + pieces - 1) / pieces;
}

// dst += lhs * rhs (dst -= lhs * rhs when subtract). no scalar factor: a
// scaled operand would be evaluated into a heap temporary by Eigen's outer
// products (inner dimension 1)
template <class Dst, class Lhs, class Rhs>
void gemm_add(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool subtract = false) {
  const Eigen::Index m = dst.rows(), n = dst.cols(), d = lhs.cols();
  const Eigen::Index bm = piece(m), bn = piece(n), bd = piece(d);
  for (Eigen::Index j = 0; j < n; j += bn) {
    const Eigen::Index nj = std::min(bn, n - j);
    for (Eigen::Index i = 0; i < m; i += bm) {
      const Eigen::Index mi = std::min(bm, m - i);
      for (Eigen::Index p = 0; p < d; p += bd) {
        const Eigen::Index dp = std::min(bd, d - p);
        if (subtract)
          dst.block(i, j, mi, nj).noalias() -= lhs.block(i, p, mi, dp) * rhs.block(p, j, dp, nj);
        else
          dst.block(i, j, mi, nj).noalias() += lhs.block(i, p, mi, dp) * rhs.block(p, j, dp, nj);
      }
    }
  }
}

// lower triangle of the square dst += lhs * rhs (or -=; upper part untouched)
template <class Dst, class Lhs, class Rhs>
void lower_add(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool subtract = false) {
  const Eigen::Index n = dst.rows(), d = lhs.cols();
  const Eigen::Index bn = piece(n), bd = piece(d);
  for (Eigen::Index j = 0; j < n; j += bn) {
    const Eigen::Index nj = std::min(bn, n - j);
    for (Eigen::Index p = 0; p < d; p += bd) {
      const Eigen::Index dp = std::min(bd, d - p);
      auto tri = dst.block(j, j, nj, nj).template triangularView<Eigen::Lower>();
      if (subtract)
        tri -= lhs.block(j, p, nj, dp) * rhs.block(p, j, dp, nj);
      else
        tri += lhs.block(j, p, nj, dp) * rhs.block(p, j, dp, nj);
    }
    if (j + nj < n)
      gemm_add(dst.block(j + nj, j, n - j - nj, nj), lhs.middleRows(j + nj, n - j - nj),
               rhs.middleCols(j, nj), subtract);
  }
}

// asks the cache for the bytes [p, p + bytes): the stages are separate
// allocations, so a sweep over the horizon jumps to memory that hardware
// prefetchers do not predict. a sweep prefetches the next stage while it
// works on the current one (into the second-level cache: the first level
// has too few slots for a stage's lines, and the loads then wait for them)
inline void prefetch(const void* p, size_t bytes) {
  const char* c = static_cast<const char*>(p);
  for (size_t o = 0; o < bytes; o += 64) __builtin_prefetch(c + o, 0, 2);
}
template <class M>
void prefetch(const M& m) {
  prefetch(m.data(), sizeof(double) * static_cast<size_t>(m.size()));
}

// in place, the Cholesky factorisation of the leading square of the panel
// a (rows >= columns; its lower part is read) and the rows below it
// divided by the factor's transpose: for a = [A11; A21] with A11 = L L^T,
// a becomes [L; A21 L^{-T}] (the upper triangle of the square is left as it
// was). blocks of kPanel columns: each block is updated by the columns to
// its left in one product, then factored column by column. false if A11 is
// not positive definite (a pivot not > 0 or not finite)
constexpr Eigen::Index kPanel = 8;
template <class M>
bool panel_cholesky(M&& a) {
  const Eigen::Index n = a.rows(), m = a.cols();
  for (Eigen::Index j = 0; j < m; j += kPanel) {
    const Eigen::Index b = std::min(kPanel, m - j), r = n - j;
    if (j > 0) gemm_add(a.block(j, j, r, b), a.block(j, 0, r, j), a.block(j, 0, b, j).transpose(), true);
    for (Eigen::Index c = 0; c < b; ++c) {
      Eigen::Map<VectorXd> col(&a(j + c, j + c), r - c);
      for (Eigen::Index p = 0; p < c; ++p) {
        const Eigen::Map<const VectorXd> lp(&a(j + c, j + p), r - c);
        col -= lp[0] * lp;
      }
      const double d = col[0];
      if (!(d > 0) || !std::isfinite(d)) return false;
      col *= 1.0 / std::sqrt(d);
    }
  }
  return true;
}

// dst whole (square) from the lower triangle of src, the symmetric matrix
// kept whole: its column blocks are then plain operands
template <class Dst, class Src>
void symmetric_from_lower(Dst&& dst, const Src& src) {
  const Eigen::Index n = dst.rows();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j; i < n; ++i) dst(i, j) = dst(j, i) = src(i, j);
}


}  // namespace cablesim::qp::detail
