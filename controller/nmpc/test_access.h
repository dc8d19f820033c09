// diagnostics of an Nmpc for tests: not part of the control interface.
#pragma once

#include "controller/nmpc/nmpc.h"

namespace cablesim::qp {
struct OcpQpSolution;
}

namespace cablesim::nmpc {

struct NmpcTestAccess {
  // nonzero entries of the current QP data outside the structure declared to
  // the QP solver at construction (0 unless a block writes an entry the
  // structure probe did not see; -1 if no structure was declared).
  static long structure_violations(const Nmpc& nmpc);
  // the QP iterate the next step starts from: the steps of x and u from the
  // linearisation point in its tangent coordinates, the multipliers and
  // slacks of the dynamics and of the constraint rows, in the QP's units
  // (the rows scaled as the NMPC builds them). it first completes an update
  // the last feedback left to the next preparation (see
  // qp::OcpQpOptions::rt_defer_update).
  static const qp::OcpQpSolution& qp_iterate(Nmpc& nmpc);
};

}  // namespace cablesim::nmpc
