#include "bridge/bridge.h"

#include <stdexcept>

namespace cablesim::bridge {

namespace {

// the free joint of a body: its qpos and qvel addresses
void free_joint(const mjModel* m, int body, int& qpos, int& qvel) {
  const int j = m->body_jntadr[body];
  if (j < 0 || m->jnt_type[j] != mjJNT_FREE) {
    throw std::runtime_error(std::string("body '") + mj_id2name(m, mjOBJ_BODY, body) + "' has no free joint");
  }
  qpos = m->jnt_qposadr[j];
  qvel = m->jnt_dofadr[j];
}

Vec3 vec(const mjtNum* x) { return Vec3(x[0], x[1], x[2]); }

}  // namespace

Bridge::Bridge(const mjModel* m, const models::ModelIndex& ix, const scenario::Scenario& s)
    : com_(s.load.com_offset[0], s.load.com_offset[1], s.load.com_offset[2]) {
  free_joint(m, ix.load_body, load_qpos_, load_qvel_);
  for (int i = 0; i < ix.n_uavs(); ++i) {
    int qp = 0, qv = 0;
    free_joint(m, ix.uav_body[i], qp, qv);
    uav_qpos_.push_back(qp);
    uav_qvel_.push_back(qv);
    const auto& a = s.uavs[i].attach;
    attach_.emplace_back(a[0], a[1], a[2]);
  }
}

Measurement Bridge::make_measurement() const {
  Measurement m;
  m.cables.resize(uav_qpos_.size());
  m.uavs.resize(uav_qpos_.size());
  return m;
}

void Bridge::measure(const mjData* d, Measurement& out) const {
  out.t = d->time;
  // load frame origin: free joint position and world velocity; angular velocity
  // and acceleration are in the load frame
  const Vec3 o = vec(d->qpos + load_qpos_);
  const Vec4 q(d->qpos[load_qpos_ + 3], d->qpos[load_qpos_ + 4], d->qpos[load_qpos_ + 5], d->qpos[load_qpos_ + 6]);
  const Mat3 R = quat_to_rot(q.normalized());
  const Vec3 vo = vec(d->qvel + load_qvel_), w = vec(d->qvel + load_qvel_ + 3);
  const Vec3 ao = vec(d->qacc + load_qvel_), dw = vec(d->qacc + load_qvel_ + 3);
  // a point fixed at b in the load frame
  auto point_vel = [&](const Vec3& b) -> Vec3 { return vo + R * w.cross(b); };
  auto point_acc = [&](const Vec3& b) -> Vec3 { return ao + R * (dw.cross(b) + w.cross(w.cross(b))); };
  out.load.p = o + R * com_;
  out.load.v = point_vel(com_);
  out.load.q = q.normalized();
  out.load.omega = w;
  out.load.omega_dot = dw;

  for (size_t i = 0; i < uav_qpos_.size(); ++i) {
    controller::State& u = out.uavs[i];
    u.p = vec(d->qpos + uav_qpos_[i]);
    u.q = Vec4(d->qpos[uav_qpos_[i] + 3], d->qpos[uav_qpos_[i] + 4], d->qpos[uav_qpos_[i] + 5],
               d->qpos[uav_qpos_[i] + 6]).normalized();
    u.v = vec(d->qvel + uav_qvel_[i]);
    u.omega = vec(d->qvel + uav_qvel_[i] + 3);
    const Vec3 ua = vec(d->qacc + uav_qvel_[i]);

    // cable kinematics from the relative position, velocity and acceleration
    // of the attach point: with dvec = attach - uav = L s,
    //   s_dot = (I - s s^T) dvec_dot / L,  r = s x s_dot,
    //   r_dot = s x s_ddot = s x (dvec_ddot - 2 L_dot s_dot) / L
    CableState& c = out.cables[i];
    const Vec3 dv = o + R * attach_[i] - u.p;
    const Vec3 ddv = point_vel(attach_[i]) - u.v;
    const Vec3 dda = point_acc(attach_[i]) - ua;
    const double L = dv.norm();
    c.span = L;
    c.s = dv / L;
    c.span_rate = c.s.dot(ddv);
    const Vec3 s_dot = (ddv - c.s * c.span_rate) / L;
    c.r = c.s.cross(s_dot);
    c.r_dot = c.s.cross(dda - 2 * c.span_rate * s_dot) / L;
  }
}

}  // namespace cablesim::bridge
