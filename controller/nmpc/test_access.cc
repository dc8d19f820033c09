#include "controller/nmpc/test_access.h"

#include "controller/nmpc/nmpc_impl.h"

namespace cablesim::nmpc {

long NmpcTestAccess::structure_violations(const Nmpc& nmpc) {
  const detail::NmpcCore& m = *nmpc.impl_;
  return m.solver.outside_structure(m.data);
}

const qp::OcpQpSolution& NmpcTestAccess::qp_iterate(Nmpc& nmpc) {
  nmpc.impl_->solver.complete_update(nmpc.impl_->sol);
  return nmpc.impl_->sol;
}

}  // namespace cablesim::nmpc
