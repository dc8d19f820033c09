#include "controller/nmpc/test_access.h"

#include "controller/nmpc/nmpc_impl.h"

namespace cablesim::nmpc {

long NmpcTestAccess::structure_violations(Nmpc& nmpc) {
  detail::NmpcCore& m = *nmpc.impl_;
  long n = m.solver.outside_structure(m.data);
  // the hot blocks, as node 0's (hot_ok implies a declared structure)
  if (m.hot_ok) {
    m.swap_hot(0);
    n += m.solver.outside_structure(m.data);
    m.swap_hot(0);
  }
  return n;
}

const qp::OcpQpSolution& NmpcTestAccess::qp_iterate(Nmpc& nmpc) {
  nmpc.impl_->solver.complete_update(nmpc.impl_->sol);
  return nmpc.impl_->sol;
}

}  // namespace cablesim::nmpc
