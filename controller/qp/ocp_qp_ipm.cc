// the interior-point method: the Newton systems of Mehrotra's
// predictor-corrector (complementarity right-hand sides, the backward
// passes) and the iterations of solve().
#include <algorithm>
#include <cmath>

#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

using namespace detail;

void OcpQpSolver::Workspace::complementarity_stage(int k, double smu) {
  Stage& s = st[k];
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    d.rc = d.lam * d.t - smu;
    d.rcs = d.soft ? d.nu * d.s - smu : 0.0;
  }
}

void OcpQpSolver::Workspace::corrector_stage(int k, double smu) {
  Stage& s = st[k];
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    d.rc += d.dlam * d.dt - smu;
    if (d.soft) d.rcs += d.dn * d.ds - smu;
  }
}

OcpQpStatus OcpQpSolver::Workspace::newton_backward(OcpQpSolution& sol, bool x0_gain,
                                                    const Carry* carry) {
  if (carry) n_pairs = 0;
  for (int k = N(); k >= 0; --k) {
    if (carry) {
      // a deferred update of the stage first (it reads the stage's packed
      // copies of the last load): the writer and the start see its result
      if (pending == k) update_duals(pending--, sol, pending_alpha, true);
      if (carry->writer) carry->writer->write_stage(k);
      if (const OcpQpStatus s = load_stage(carry->o, carry->data, k); s != OcpQpStatus::success)
        return s;
      start_stage(k, sol, Start::carry, carry->o.rt_lift);
      if (!residual_stage(k, sol, true)) return OcpQpStatus::nan_detected;
    }
    if (!factor_stage(k, x0_gain)) return OcpQpStatus::factorization_failed;
    complementarity_stage(k, 0.0);
    backward_stage(k, false);
  }
  return OcpQpStatus::success;
}

void OcpQpSolver::Workspace::corrector_backward(double smu) {
  prefetch_sweep(N());
  for (int k = N(); k >= 0; --k) {
    if (k > 0) prefetch_sweep(k - 1);
    corrector_stage(k, smu);
    backward_stage(k, true);
  }
}

double OcpQpSolver::Workspace::complementarity_after(double a) const {
  const double comp = comp_sum[0] + a * (comp_sum[1] + a * comp_sum[2]);
  return n_pairs > 0 ? comp / n_pairs : 0.0;
}

// ---------------------------------------------------------------- solve

OcpQpStatus OcpQpSolver::begin(const OcpQpData& data, OcpQpSolution& sol, bool load) {
  stats_ = OcpQpStats{};
  ws_->prepared = false;
  if (!sizes_ok(dims_, data, sol)) return OcpQpStatus::invalid_input;
  if (!load) return OcpQpStatus::success;
  ws_->complete_update(sol);
  return ws_->load(options_, data);
}

OcpQpStatus OcpQpSolver::solve(const OcpQpData& data, OcpQpSolution& sol) {
  return solve_from(data, sol, options_.warm_start);
}

OcpQpStatus OcpQpSolver::solve_cold(const OcpQpData& data, OcpQpSolution& sol) {
  return solve_from(data, sol, false);
}

OcpQpStatus OcpQpSolver::solve_from(const OcpQpData& data, OcpQpSolution& sol, bool warm) {
  const auto t_start = std::chrono::steady_clock::now();
  const OcpQpOptions& o = options_;
  Workspace& w = *ws_;
  auto finish = [&](OcpQpStatus s) { return stamp(stats_, &OcpQpStats::solve_time_s, t_start, s); };

  if (const OcpQpStatus s = begin(data, sol, true); s != OcpQpStatus::success) return finish(s);
  if (warm)
    w.start(data.x0, sol, Workspace::Start::warm, o.warm_start_min, o.warm_start_mu);
  else
    w.start(data.x0, sol, Workspace::Start::cold, o.init_value);

  OcpQpStatus status = OcpQpStatus::max_iterations;
  for (int it = 0;; ++it) {
    const bool finite_res = w.residuals(sol);
    const double mu = w.residual_stats(stats_);
    stats_.iterations = it;
    if (!finite_res) {
      status = OcpQpStatus::nan_detected;
      break;
    }
    if (stats_.res_stationarity <= o.tol_stationarity && stats_.res_equality <= o.tol_equality &&
        stats_.res_inequality <= o.tol_inequality && mu <= o.tol_complementarity) {
      status = OcpQpStatus::success;
      break;
    }
    if (it >= o.max_iterations) {
      status = OcpQpStatus::max_iterations;
      break;
    }
    // predictor (affine scaling)
    if (const OcpQpStatus s = w.newton_backward(sol, false, nullptr); s != OcpQpStatus::success) {
      status = s;
      break;
    }
    // (without pairs this is the step taken)
    double bound = w.forward(nullptr);
    if (w.n_pairs > 0) {
      // centring parameter from the affine step, then the corrector
      const double mu_aff = w.complementarity_after(bound);
      const double ratio = mu > 0 ? std::clamp(mu_aff / mu, 0.0, 1.0) : 0.0;
      // floor at a tenth of the tolerance: driving mu far below it blows up the
      // barrier weights (1e17) and breaks the Riccati factorisation
      const double smu = std::max(ratio * ratio * ratio * mu, 0.1 * o.tol_complementarity);
      w.corrector_backward(smu);
      bound = w.forward(nullptr);
    }
    double alpha = 1.0;
    if (w.n_pairs > 0) alpha = std::min(1.0, o.tau * bound);
    if (!std::isfinite(alpha)) {
      status = OcpQpStatus::nan_detected;
      break;
    }
    if (alpha < 1e-12) {
      stats_.iterations = it + 1;
      status = OcpQpStatus::step_too_small;
      break;
    }
    w.update(sol, alpha);
  }

  // multiplier of x_0 = x0: the x-part of the stage-0 gradient without it
  if (status != OcpQpStatus::nan_detected) sol.lam_x0 = w.st[0].rz.tail(w.st[0].nx);
  return finish(status);
}

}  // namespace cablesim::qp
