#include "controller/nmpc/uav_reference.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cablesim::nmpc {

using namespace layout;

UavKinematics uav_kinematics(const ModelParams& model, const CRef& x, const CRef& u,
                             const Vec3& vdot, const Vec3& wdot, int i) {
  const Mat3 R = quat_to_rot(x.segment<4>(kQ));
  const Vec3 w = x.segment<3>(kW);
  const Vec3& rho = model.attach[i];
  const double l = model.cable_length[i];
  const Vec3 si = x.segment<3>(s(i)), ri = x.segment<3>(r(i)), rdi = x.segment<3>(rdot(i));
  // s_dot = r x s, s_ddot = rdot x s + r x (r x s)
  const Vec3 sd = ri.cross(si);
  const Vec3 sdd = rdi.cross(si) + ri.cross(sd);
  UavKinematics k;
  k.p = x.segment<3>(kP) + R * rho - l * si;
  k.v = x.segment<3>(kV) + R * w.cross(rho) - l * sd;
  k.a = vdot + R * (wdot.cross(rho) + w.cross(w.cross(rho))) - l * sdd;
  k.f = model.uav_mass[i] * (k.a - model.gravity) - u[t(i)] * si;
  return k;
}

Vec4 attitude_from_thrust(const Vec3& z, double psi) {
  const Vec3 e(std::cos(psi), std::sin(psi), 0.0);
  Vec3 y = z.cross(e);
  if (y.norm() < 1e-9) {
    // thrust axis along the heading: use the perpendicular horizontal axis
    const Vec3 e_perp(-std::sin(psi), std::cos(psi), 0.0);
    y = e_perp - e_perp.dot(z) * z;
  }
  y.normalize();
  Mat3 R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return rot_to_quat(R);
}

// q_dot = 1/2 Q(q) [0, omega] integrated with the trapezoidal rule over dt:
//   q1 - q0 = dt/4 (Q(q0) + Q(q1)) [0, omega]   (omega constant)
// Q is linear in q, Q(a)^-1 = Q(conj a) / |a|^2, hence with a = q0 + q1
//   [0, omega] = 4 / (dt |a|^2) conj(a) (x) (q1 - q0),
// whose scalar part a . (q1 - q0) = |q1|^2 - |q0|^2 vanishes for unit q. for a
// constant rate it returns 4 tan(theta/4)/dt (theta the angle turned), i.e.
// the exact rate to O(theta^3): the constant body rate that carries q0 to q1
// (slerp), approximated to O(theta^3). q1 is first put in the hemisphere of q0.
Vec3 trapezoid_body_rate(const Vec4& q0, const Vec4& q1_in, double dt) {
  const Vec4 q1 = q0.dot(q1_in) < 0 ? Vec4(-q1_in) : q1_in;
  const Vec4 a = q0 + q1;
  const Vec4 w = quat_mul(quat_conj(a), q1 - q0) * (4.0 / (dt * a.squaredNorm()));
  return w.tail<3>();
}

UavReferenceBuilder::UavReferenceBuilder(const LoadCableModel& model, int nodes, double dt,
                                         ReferenceInput input)
    : model_(model), N_(nodes), dt_(dt), input_(input), xdot_(model.nx()) {}

void UavReferenceBuilder::build(const std::vector<Eigen::VectorXd>& xs,
                                const std::vector<Eigen::VectorXd>& us,
                                const std::vector<double>& headings,
                                std::vector<std::vector<UavReference>>& refs) {
  const int n = model_.n();
  for (int k = 0; k <= N_; ++k) {
    const Eigen::VectorXd& u = us[std::min(k, N_ - 1)];
    model_.dynamics(xs[k], u, xdot_);
    const Vec3 vdot = xdot_.segment<3>(kV), wdot = xdot_.segment<3>(kW);
    for (int i = 0; i < n; ++i) {
      const UavKinematics kin = uav_kinematics(model_.params(), xs[k], u, vdot, wdot, i);
      UavReference& ref = refs[i][k];
      ref.p = kin.p;
      ref.v = kin.v;
      ref.a = kin.a;
      ref.thrust = kin.f.norm();
      ref.z = ref.thrust > 1e-9 ? Vec3(kin.f / ref.thrust) : Vec3::UnitZ();
      ref.q = attitude_from_thrust(ref.z, headings[i]);
      ref.cable_force = u[t(i)] * xs[k].segment<3>(s(i));
    }
  }
  // the intervals' ends: the next node's references, or its state with the
  // interval's input
  for (int k = 0; k <= N_; ++k) {
    const bool own = input_ == ReferenceInput::interval && k < N_;
    if (own) model_.dynamics(xs[k + 1], us[k], xdot_);
    for (int i = 0; i < n; ++i) {
      UavReference& ref = refs[i][k];
      const UavReference& next = refs[i][std::min(k + 1, N_)];
      if (!own) {
        ref.a_end = next.a;
        ref.thrust_end = next.thrust;
        ref.q_end = next.q;
        ref.cable_force_end = next.cable_force;
        continue;
      }
      const UavKinematics kin = uav_kinematics(model_.params(), xs[k + 1], us[k], xdot_.segment<3>(kV),
                                               xdot_.segment<3>(kW), i);
      ref.a_end = kin.a;
      ref.thrust_end = kin.f.norm();
      const Vec3 z = ref.thrust_end > 1e-9 ? Vec3(kin.f / ref.thrust_end) : Vec3::UnitZ();
      ref.q_end = attitude_from_thrust(z, headings[i]);
      ref.cable_force_end = us[k][t(i)] * xs[k + 1].segment<3>(s(i));
    }
  }
  // body rates from the attitudes at the ends of every interval
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < N_; ++k)
      refs[i][k].omega = trapezoid_body_rate(refs[i][k].q, refs[i][k].q_end, dt_);
    refs[i][N_].omega = refs[i][N_ - 1].omega;
  }
}

UavReference interpolate_uav_reference(const std::vector<UavReference>& refs, double dt,
                                       double tau) {
  const int N = static_cast<int>(refs.size()) - 1;
  if (N == 0) return refs[0];
  const double tc = std::clamp(tau, 0.0, N * dt);
  const int k = std::min(static_cast<int>(tc / dt), N - 1);
  const double a = tc / dt - k;
  const UavReference& r0 = refs[k];
  const UavReference& r1 = refs[k + 1];
  UavReference out;
  // cubic Hermite basis on [0, 1]
  const double a2 = a * a, a3 = a2 * a;
  const double h00 = 2 * a3 - 3 * a2 + 1, h10 = a3 - 2 * a2 + a, h01 = -2 * a3 + 3 * a2,
               h11 = a3 - a2;
  out.p = h00 * r0.p + h10 * dt * r0.v + h01 * r1.p + h11 * dt * r1.v;
  out.v = (1 - a) * r0.v + a * r1.v;
  out.a = (1 - a) * r0.a + a * r0.a_end;
  out.thrust = (1 - a) * r0.thrust + a * r0.thrust_end;
  out.cable_force = (1 - a) * r0.cable_force + a * r0.cable_force_end;
  out.omega = r0.omega;
  const Eigen::Quaterniond q0(r0.q[0], r0.q[1], r0.q[2], r0.q[3]);
  const Eigen::Quaterniond q1(r0.q_end[0], r0.q_end[1], r0.q_end[2], r0.q_end[3]);
  const Eigen::Quaterniond qa = q0.slerp(a, q1).normalized();
  out.q = Vec4(qa.w(), qa.x(), qa.y(), qa.z());
  out.z = quat_to_rot(out.q).col(2);
  return out;
}

}  // namespace cablesim::nmpc
