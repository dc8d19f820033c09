// options and status codes of the OCP QP solver. see ocp_qp_options.h.
#include "controller/qp/ocp_qp_options.h"

#include "controller/qp/ocp_qp_aux.h"

namespace cablesim::qp {

using detail::finite;
using detail::require;

void OcpQpOptions::validate() const {
  require(max_iterations >= 1, "max_iterations must be >= 1");
  require(tol_stationarity > 0 && tol_equality > 0 && tol_inequality > 0 && tol_complementarity > 0,
          "tolerances must be > 0");
  require(regularization >= 0 && finite(regularization), "regularization must be finite and >= 0");
  require(tau > 0 && tau < 1, "tau must be in (0, 1)");
  require(init_value > 0 && finite(init_value), "init_value must be finite and > 0");
  require(warm_start_min > 0 && finite(warm_start_min), "warm_start_min must be finite and > 0");
  require(warm_start_mu >= 0 && finite(warm_start_mu), "warm_start_mu must be finite and >= 0");
  require(rt_mu_min >= 0 && finite(rt_mu_min), "rt_mu_min must be finite and >= 0");
  require(rt_lift > 0 && finite(rt_lift), "rt_lift must be finite and > 0");
}

const char* to_string(OcpQpStatus s) {
  switch (s) {
    case OcpQpStatus::success: return "success";
    case OcpQpStatus::max_iterations: return "max_iterations";
    case OcpQpStatus::nan_detected: return "nan_detected";
    case OcpQpStatus::factorization_failed: return "factorization_failed";
    case OcpQpStatus::step_too_small: return "step_too_small";
    case OcpQpStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

}  // namespace cablesim::qp
