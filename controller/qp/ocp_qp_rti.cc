// the real-time step: one interior-point Newton step split into prepare()
// (everything but the effect of x_0) and feedback() (the forward sweep from
// the measured x_0), and the deferred update.
#include <algorithm>
#include <cmath>

#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

using namespace detail;

OcpQpStatus OcpQpSolver::prepare(const OcpQpData& data, OcpQpSolution& sol, OcpQpStageWriter* writer) {
  const auto t_start = std::chrono::steady_clock::now();
  const OcpQpOptions& o = options_;
  Workspace& w = *ws_;
  auto finish = [&](OcpQpStatus s) { return stamp(stats_, &OcpQpStats::prepare_time_s, t_start, s); };

  if (const OcpQpStatus s = begin(data, sol, false); s != OcpQpStatus::success) return finish(s);
  // data, start point, residuals, factorisation and the predictor's
  // backward sweep in one pass
  sol.x[0] = data.x0;
  const Workspace::Carry carry{o, data, writer};
  const OcpQpStatus nb = w.newton_backward(sol, true, &carry);
  stats_.factor_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (nb != OcpQpStatus::success) return finish(nb);
  const double mu = w.residual_stats(stats_);
  // Mehrotra's predictor-corrector with the predicted x_0 (dx_0 = 0): the
  // affine step sets the centring and the second-order term; vector sweeps
  // only, the factorisation is shared
  if (w.n_pairs > 0) {
    const double mu_aff = w.complementarity_after(w.forward(nullptr));
    const double ratio = mu > 0 ? std::clamp(mu_aff / mu, 0.0, 1.0) : 0.0;
    w.corrector_backward(std::max(ratio * ratio * ratio * mu, o.rt_mu_min));
    // the step length this would give if x_0 stays at data.x0
    stats_.step_length = std::min(1.0, o.tau * w.forward(nullptr));
  }
  w.prepared = true;
  return finish(OcpQpStatus::success);
}

OcpQpStatus OcpQpSolver::feedback(const Eigen::Ref<const Eigen::VectorXd>& x0, OcpQpSolution& sol) {
  const auto t_start = std::chrono::steady_clock::now();
  Workspace& w = *ws_;
  auto finish = [&](OcpQpStatus s) { return stamp(stats_, &OcpQpStats::solve_time_s, t_start, s); };
  if (!w.prepared || x0.size() != dims_.nx[0]) return finish(OcpQpStatus::invalid_input);
  w.prepared = false;
  if (!x0.allFinite()) return finish(OcpQpStatus::nan_detected);
  // forward sweep from the step of x_0 (prepared start point -> measurement)
  w.dx0 = x0 - sol.x[0];
  const double bound = w.forward(&w.dx0);
  const double alpha = w.n_pairs > 0 ? std::min(1.0, options_.tau * bound) : 1.0;
  stats_.iterations = 1;
  stats_.step_length = alpha;
  if (!std::isfinite(alpha)) return finish(OcpQpStatus::nan_detected);
  if (alpha < 1e-12) return finish(OcpQpStatus::step_too_small);
  if (options_.rt_defer_update && !matrices_read_after_load()) {
    for (int k = 0; k <= dims_.N; ++k) w.update_primal(k, sol, alpha);
    w.pending = dims_.N;
    w.pending_alpha = alpha;
    return finish(OcpQpStatus::success);
  }
  w.update(sol, alpha);
  // multiplier of x_0 = x0: the x-part of the stage-0 gradient at the new
  // point without it (as at the end of solve())
  const bool finite_res = w.residual_stage(0, sol, false);
  sol.lam_x0 = w.st[0].rz.tail(w.st[0].nx);
  return finish(finite_res ? OcpQpStatus::success : OcpQpStatus::nan_detected);
}

void OcpQpSolver::complete_update(OcpQpSolution& sol) { ws_->complete_update(sol); }

bool OcpQpSolver::update_pending() const { return ws_->pending >= 0; }

}  // namespace cablesim::qp
