// the iterate: its start point (cold, warm or carried), the residuals of
// the KKT conditions at it, and its update by a step (all at once or, in
// the real-time mode, the duals deferred stage by stage).
#include <algorithm>
#include <cmath>

#include "controller/qp/ocp_qp_aux.h"
#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

using namespace detail;

namespace {
// the pair (a, b) raised onto a product of at least mu: the smaller factor
// raised, or both to sqrt(mu) where the larger one is below it
void centre(double& a, double& b, double mu) {
  if (a * b >= mu) return;
  const double hi = std::max(a, b), root = std::sqrt(mu);
  if (hi < root) {
    a = b = root;
    return;
  }
  (a < b ? a : b) = mu / hi;
}
}  // namespace

void OcpQpSolver::Workspace::start_stage(int k, OcpQpSolution& sol, Start mode, double v0, double mu0) {
  const int n_stages = N();
  const bool warm = mode != Start::cold;
  Stage& s = st[k];
  if (!warm) {
    if (k > 0) sol.x[k].setZero();
    sol.u[k].setZero();
    if (k < n_stages) sol.pi[k].setZero();
  }
  s.z.head(s.nu) = sol.u[k];
  s.z.tail(s.nx) = sol.x[k];
  cd_mul(s, s.z, s.g);
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    const SolSide o = sol_side(sol, k, d);
    if (warm) {
      d.s = d.soft ? std::max(o.s, v0) : 0.0;
      d.lam = std::max(o.lam, v0);
    } else {
      d.s = d.soft ? v0 : 0.0;
      d.lam = v0;
    }
    const Penalty pen = side_penalty(s, d);
    const double t = d.sg() * (s.g[d.row] - side_bound(s, d)) + d.s, nu = pen.z + pen.Z * d.s - d.lam;
    if (mode == Start::carry) {
      // consistent with the primal start, but no slack falls below a
      // tenth of its previous value (the rest of the change of the rows
      // stays a residual for the Newton step): an active set that changes
      // keeps the iterate away from the boundary
      constexpr double kKeep = 0.1;
      d.t = std::max({t, kKeep * o.t, v0});
      d.nu = d.soft ? std::max({nu, kKeep * o.nu, v0}) : 0.0;
    } else {
      // consistent with the primal start where that is interior
      d.t = std::max(t, v0);
      d.nu = d.soft ? std::max(nu, v0) : 0.0;
      if (mu0 > 0) {
        centre(d.t, d.lam, mu0);
        if (d.soft) centre(d.s, d.nu, mu0);
      }
    }
  }
  // the solution: the absent sides fixed (t = 1, the others 0), the sides'
  // start values
  for (VectorXd* v : {&sol.lam_lg[k], &sol.lam_ug[k], &sol.sl[k], &sol.su[k], &sol.lam_sl[k],
                      &sol.lam_su[k]})
    v->setZero();
  sol.tl[k].setOnes();
  sol.tu[k].setOnes();
  for (int j = 0; j < s.n_side; ++j) store(sol, k, s.side[j]);
}

void OcpQpSolver::Workspace::start(const VectorXd& x0, OcpQpSolution& sol, Start mode, double v0, double mu0) {
  sol.x[0] = x0;
  for (int k = 0; k <= N(); ++k) start_stage(k, sol, mode, v0, mu0);
}

bool OcpQpSolver::Workspace::residual_stage(int k, const OcpQpSolution& sol, bool z_current) {
  const int n_stages = N();
  Stage& s = st[k];
  if (!z_current) {
    s.z.head(s.nu) = sol.u[k];
    s.z.tail(s.nx) = sol.x[k];
    cd_mul(s, s.z, s.g);
  }
  side_difference(s, &Side::lam);
  hess_mul(s, s.z, s.rz);
  cdt_add(s, s.e, s.rz);
  s.res_e = 0;
  if (k < n_stages) {
    bat_add(s, sol.pi[k], s.rz, 0, s.nz);
    s.rb.setZero();
    ba_mul_add(s, s.z, s.rb);
    s.rb += *s.b - sol.x[k + 1];
    s.res_e = inf_norm(s.rb);
  }
  if (k > 0) {
    s.rz.tail(s.nx) -= sol.pi[k - 1];
    s.res_s = inf_norm(s.rz);
  } else {
    s.res_s = inf_norm(s.rz.head(s.nu));
  }
  // the sides: residuals, complementarity, violation of the bounds
  double rs = 0, ri = 0, comp = 0, viol = 0, probe = s.rz.sum();
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    const double dev = d.sg() * (s.g[d.row] - side_bound(s, d));
    const Penalty pen = side_penalty(s, d);
    d.rt = dev + d.s - d.t;
    d.rs = d.soft ? pen.z + pen.Z * d.s - d.lam - d.nu : 0.0;
    rs = std::max(rs, std::abs(d.rs));
    ri = std::max(ri, std::abs(d.rt));
    comp += d.lam * d.t + d.nu * d.s;
    viol = std::max(viol, -dev);
    probe += d.rt + d.rs;
  }
  s.res_s = std::max(s.res_s, rs);
  s.res_i = ri;
  s.comp = comp;
  s.viol = viol;
  // a NaN anywhere in the residuals (the norms' max may skip one)
  probe += comp;
  if (k < n_stages) probe += s.rb.sum();
  return std::isfinite(probe);
}

bool OcpQpSolver::Workspace::residuals(const OcpQpSolution& sol) {
  bool ok = true;
  for (int k = 0; k <= N(); ++k) ok = residual_stage(k, sol, false) && ok;
  return ok;
}

double OcpQpSolver::Workspace::residual_stats(OcpQpStats& stats) const {
  double rs = 0, re = 0, ri = 0, viol = 0, comp = 0;
  for (const Stage& s : st) {
    rs = std::max(rs, s.res_s);
    re = std::max(re, s.res_e);
    ri = std::max(ri, s.res_i);
    viol = std::max(viol, s.viol);
    comp += s.comp;
  }
  const double mu = n_pairs > 0 ? comp / n_pairs : 0.0;
  stats.res_stationarity = rs;
  stats.res_equality = re;
  stats.res_inequality = ri;
  stats.res_complementarity = mu;
  stats.max_violation = viol;
  return mu;
}

void OcpQpSolver::Workspace::update_primal(int k, OcpQpSolution& sol, double alpha) {
  const Stage& s = st[k];
  sol.u[k] += alpha * s.dz.head(s.nu);
  sol.x[k] += alpha * s.dz.tail(s.nx);
}

void OcpQpSolver::Workspace::update_duals(int k, OcpQpSolution& sol, double alpha, bool x0_multiplier) {
  Stage& s = st[k];
  // the step of pi_{k-1} from the x rows of the Newton system of stage k
  // (the x-stationarity, linearised): rz + H dz + CD^T (dlam_u - dlam_l)
  // + BA^T dpi_k - [0; dpi_{k-1}] = 0. the same step as P_k dx_k + p_k of
  // the Riccati recursion, without keeping P_k. at k = 0 these rows give the
  // multiplier of x_0 = x0 instead: the gradient is affine in the iterate,
  // so at the new point it is rz + alpha (gn - rz)
  if (k > 0 || x0_multiplier) {
    s.gn = s.rz;
    hess_mul_add(s, s.dz, s.gn);
    side_difference(s, &Side::dlam);
    cdt_add(s, s.e, s.gn);
    if (k < N()) bat_add(s, s.dpi, s.gn, s.nu, s.nz);
  }
  if (k > 0) {
    Stage& p = st[k - 1];
    p.dpi = s.gn.tail(s.nx);
    sol.pi[k - 1] += alpha * p.dpi;
  } else if (x0_multiplier) {
    sol.lam_x0 = s.rz.tail(s.nx) + alpha * (s.gn.tail(s.nx) - s.rz.tail(s.nx));
  }
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    d.t += alpha * d.dt;
    d.lam += alpha * d.dlam;
    d.s += alpha * d.ds;
    d.nu += alpha * d.dn;
    store(sol, k, d);
  }
}

void OcpQpSolver::Workspace::update(OcpQpSolution& sol, double alpha) {
  for (int k = N(); k >= 0; --k) {
    update_duals(k, sol, alpha, false);
    update_primal(k, sol, alpha);
  }
}

void OcpQpSolver::Workspace::complete_update(OcpQpSolution& sol) {
  for (; pending >= 0; --pending) update_duals(pending, sol, pending_alpha, true);
}

}  // namespace cablesim::qp
