#include "models/mjcf.h"

#include "scenarios/keys.h"

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>

namespace cablesim::models {

namespace {

using scenario::Arr3;
using scenario::CableModel;
using scenario::UavSpec;

constexpr double kPi = 3.14159265358979323846;

std::string v3(const Arr3& a) {
  std::ostringstream o;
  o.precision(12);
  o << a[0] << " " << a[1] << " " << a[2];
  return o.str();
}

std::string num(double x) {
  std::ostringstream o;
  o.precision(12);
  o << x;
  return o.str();
}

void header(std::ostringstream& x, const std::string& name, double timestep, const char* integrator) {
  x << "<mujoco model=\"" << name << "\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << num(timestep) << "\" integrator=\"" << integrator
    << "\" gravity=\"0 0 -9.81\"/>\n"
    << "  <visual>\n    <global offwidth=\"1920\" offheight=\"1080\"/>\n"
    << "    <quality shadowsize=\"2048\"/>\n  </visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.25 0.28 0.3\" rgb2=\"0.33 0.36 0.38\""
       " width=\"512\" height=\"512\"/>\n"
    << "    <material name=\"grid\" texture=\"grid\" texrepeat=\"1 1\" texuniform=\"true\"/>\n"
    << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.7 0.85\" rgb2=\"0.1 0.15 0.25\""
       " width=\"256\" height=\"256\"/>\n"
    << "  </asset>\n";
}

// a quadrotor body: free joint, inertial, arms and rotor discs, rotor sites
void uav_body(std::ostringstream& x, int i, const UavSpec& u, const Arr3& pos, const std::string& children) {
  const std::string n = "uav" + std::to_string(i);
  const double a = u.arm_length;
  x << "    <body name=\"" << n << "\" pos=\"" << v3(pos) << "\">\n"
    << "      <freejoint name=\"" << n << "_joint\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << num(u.mass) << "\" diaginertia=\"" << v3(u.inertia) << "\"/>\n"
    << "      <geom name=\"" << n << "_hub\" type=\"box\" size=\"" << num(0.3 * a) << " " << num(0.3 * a) << " "
    << num(0.1 * a) << "\" rgba=\"0.15 0.15 0.18 1\" mass=\"0\"/>\n"
    << "      <site name=\"" << n << "_com\" pos=\"0 0 0\" size=\"0.01\"/>\n";
  for (int k = 0; k < 4; ++k) {
    const double th = kPi / 4 + k * kPi / 2;
    const Arr3 r{a * std::cos(th), a * std::sin(th), 0};
    x << "      <geom name=\"" << n << "_arm" << k << "\" type=\"capsule\" fromto=\"0 0 0 " << v3(r)
      << "\" size=\"" << num(0.04 * a) << "\" rgba=\"0.2 0.2 0.22 1\" mass=\"0\" contype=\"0\" conaffinity=\"0\"/>\n"
      << "      <geom name=\"" << n << "_prop" << k << "\" type=\"cylinder\" pos=\"" << r[0] << " " << r[1] << " "
      << num(0.12 * a) << "\" size=\"" << num(0.45 * a) << " " << num(0.01 * a) << "\" rgba=\""
      << (k % 2 == 0 ? "0.9 0.5 0.1 0.6" : "0.2 0.6 0.9 0.6")
      << "\" mass=\"0\" contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n"
      << "      <site name=\"" << n << "_rotor" << k << "\" pos=\"" << v3(r) << "\" size=\"0.01\"/>\n";
  }
  x << children << "    </body>\n";
}

// a motor with a first-order lag (activation state "filter")
bool lagged(const UavSpec& u) { return u.rotor_time_constant > 0; }

// one motor per rotor; diagonal rotors spin the same way (see docs/conventions.md)
void uav_actuators(std::ostringstream& x, int i, const UavSpec& u) {
  for (int k = 0; k < 4; ++k) {
    const double kappa = (k % 2 == 0 ? -1.0 : 1.0) * u.yaw_moment_coefficient;
    const std::string n = "uav" + std::to_string(i) + "_rotor" + std::to_string(k);
    x << "    <general name=\"" << n << "\" site=\"" << n << "\" gear=\"0 0 1 0 0 " << num(kappa)
      << "\" ctrllimited=\"true\" ctrlrange=\"0 " << num(u.rotor_max_thrust) << "\"";
    if (lagged(u)) x << " dyntype=\"filter\" dynprm=\"" << num(u.rotor_time_constant) << "\"";
    x << " gainprm=\"1\"/>\n";
  }
}

std::string quat_str(const Eigen::Quaterniond& q) {
  std::ostringstream o;
  o.precision(12);
  o << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
  return o.str();
}

// a rope: chain of capsule segments hanging from the UAV, each along its z
// axis, in the rope's static shape (scenario::static_rope): the stretch joints
// start at their static stretch (their reference ref, so that qpos0 is the
// static state; their springs are at rest at 0)
std::string rope_chain(int i, const scenario::Scenario& s) {
  const auto& c = s.cable;
  const double len = s.uavs[i].cable_length / c.segments;
  const double seg_mass = c.mass / c.segments;
  // segments in series: each one is N times stiffer than the whole cable
  const double k_seg = c.stiffness * c.segments, b_seg = c.damping * c.segments;
  const double r = 0.01;
  const double inertia_t = seg_mass * (len * len / 12 + r * r / 4), inertia_a = seg_mass * r * r / 2;
  const std::vector<scenario::RopeSegmentStatics> shape = scenario::static_rope(s, i);
  std::ostringstream x;
  std::string indent = "      ";
  // the parent's orientation (world; the UAV starts level) and the end of the
  // parent where the segment's joints sit (parent frame)
  Eigen::Quaterniond parent = Eigen::Quaterniond::Identity();
  Eigen::Vector3d joint_at = Eigen::Vector3d::Zero();
  for (int k = 0; k < c.segments; ++k) {
    const std::string n = "cable" + std::to_string(i) + "_seg" + std::to_string(k);
    const Eigen::Vector3d e(shape[k].axis[0], shape[k].axis[1], shape[k].axis[2]);
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), e);
    // the segment starts its stretch away from the parent's end, along its own axis
    const Eigen::Vector3d pos = joint_at + shape[k].stretch * (parent.conjugate() * e);
    x << indent << "<body name=\"" << n << "\" pos=\"" << v3({pos[0], pos[1], pos[2]}) << "\" quat=\""
      << quat_str(parent.conjugate() * q) << "\">\n"
      << indent << "  <joint name=\"" << n << "_ball\" type=\"ball\" damping=\"" << num(1e-4) << "\"/>\n"
      << indent << "  <joint name=\"" << n << "_stretch\" type=\"slide\" axis=\"0 0 1\" ref=\""
      << num(shape[k].stretch) << "\" stiffness=\"" << num(k_seg) << "\" damping=\"" << num(b_seg) << "\"/>\n"
      << indent << "  <inertial pos=\"0 0 " << num(len / 2) << "\" mass=\"" << num(seg_mass) << "\" diaginertia=\""
      << num(inertia_t) << " " << num(inertia_t) << " " << num(inertia_a) << "\"/>\n"
      << indent << "  <geom name=\"" << n << "_geom\" type=\"capsule\" fromto=\"0 0 0 0 0 " << num(len)
      << "\" size=\"" << num(r) << "\" rgba=\"0.1 0.1 0.1 1\" mass=\"0\" contype=\"0\" conaffinity=\"0\"/>\n";
    indent += "  ";
    parent = q;
    joint_at = Eigen::Vector3d(0, 0, len);
  }
  for (int k = c.segments - 1; k >= 0; --k) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  return x.str();
}

// the load: free body with its CoM offset and attach sites (load frame)
void load_body(std::ostringstream& x, const scenario::Scenario& s) {
  const auto& l = s.load;
  x << "    <body name=\"load\" pos=\"" << v3(l.position) << "\" quat=\"" << l.quaternion[0] << " " << l.quaternion[1]
    << " " << l.quaternion[2] << " " << l.quaternion[3] << "\">\n"
    << "      <freejoint name=\"load_joint\"/>\n"
    << "      <inertial pos=\"" << v3(l.com_offset) << "\" mass=\"" << num(l.mass) << "\" diaginertia=\""
    << v3(l.inertia) << "\"/>\n";
  const char* shape = scenario::kLoadShapes(l.shape);
  x << "      <geom name=\"load_geom\" type=\"" << shape << "\" size=\"";
  if (l.shape == scenario::LoadShape::box) x << v3({l.size[0] / 2, l.size[1] / 2, l.size[2] / 2});
  else if (l.shape == scenario::LoadShape::cylinder) x << num(l.size[0] / 2) << " " << num(l.size[2] / 2);
  else x << num(l.size[0] / 2);
  x << "\" rgba=\"0.8 0.3 0.2 1\" mass=\"0\"/>\n";
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    x << "      <site name=\"attach" << i << "\" pos=\"" << v3(s.uavs[i].attach) << "\" size=\"0.02\"/>\n";
  }
  x << "    </body>\n";
}

// the cables: rope chains held at the load by equalities, or spatial tendons
void cables(std::ostringstream& x, const scenario::Scenario& s) {
  const int n = static_cast<int>(s.uavs.size());
  if (s.cable.model == CableModel::rope) {
    // the last segment's free end is held at the attach point on the load, by
    // a hard equality (impedance 0.99: it carries 99 % of its force from the
    // first step, the rest as it settles within a few steps)
    x << "  <equality>\n";
    for (int i = 0; i < n; ++i) {
      x << "    <connect name=\"cable" << i << "_end\" body1=\"cable" << i << "_seg" << s.cable.segments - 1
        << "\" body2=\"load\" anchor=\"0 0 " << num(s.uavs[i].cable_length / s.cable.segments)
        << "\" solref=\"0.002 1\" solimp=\"0.99 0.99 0.001\"/>\n";
    }
    x << "  </equality>\n";
  } else {
    // spatial tendons: limited to [0, L] (rigid) so they go slack but do not stretch
    x << "  <tendon>\n";
    for (int i = 0; i < n; ++i) {
      x << "    <spatial name=\"cable" << i << "\" width=\"0.01\" rgba=\"0.1 0.1 0.1 1\"";
      if (s.cable.model == CableModel::rigid) {
        // the limit engages 1 um before full length, so a cable that starts
        // exactly taut carries its tension from the first step
        x << " limited=\"true\" range=\"0 " << num(s.uavs[i].cable_length)
          << "\" margin=\"1e-6\" solreflimit=\"0.002 1\" solimplimit=\"0.95 0.99 0.001\"";
      }
      x << ">\n      <site site=\"uav" << i << "_com\"/>\n      <site site=\"attach" << i << "\"/>\n    </spatial>\n";
    }
    x << "  </tendon>\n";
  }
}

void actuators(std::ostringstream& x, const scenario::Scenario& s) {
  const int n = static_cast<int>(s.uavs.size());
  // mujoco wants every actuator without activation state before those with
  // one: the ideal motors and the cable springs first, the lagged motors last
  // (each group in UAV order; models::ModelIndex maps UAV and rotor to the id)
  x << "  <actuator>\n";
  for (int i = 0; i < n; ++i) {
    if (!lagged(s.uavs[i])) uav_actuators(x, i, s.uavs[i]);
  }
  if (s.cable.model == CableModel::elastic) {
    // tension-only spring-damper: force = k (L0 - L) - b Ldot, clipped to pull only
    for (int i = 0; i < n; ++i) {
      const double k = s.cable.stiffness, L0 = s.uavs[i].cable_length;
      x << "    <general name=\"cable" << i << "_spring\" tendon=\"cable" << i
        << "\" gainprm=\"0\" biastype=\"affine\" biasprm=\"" << num(k * L0) << " " << num(-k) << " "
        << num(-s.cable.damping) << "\" forcelimited=\"true\" forcerange=\"-1e9 0\"/>\n";
    }
  }
  for (int i = 0; i < n; ++i) {
    if (lagged(s.uavs[i])) uav_actuators(x, i, s.uavs[i]);
  }
  x << "  </actuator>\n";
}

}  // namespace

std::string build_mjcf(const scenario::Scenario& s) {
  // the scenario's words for integrators and shapes are MJCF's own
  std::ostringstream x;
  header(x, s.name, s.physics.timestep, scenario::kIntegrators(s.physics.integrator));
  const int n = static_cast<int>(s.uavs.size());
  const auto uav_pos = scenario::initial_uav_positions(s);
  x << "  <worldbody>\n"
    << "    <light name=\"sun\" pos=\"0 0 40\" dir=\"0 0 -1\" directional=\"true\" diffuse=\"0.8 0.8 0.8\"/>\n";
  if (s.ground_height) {
    x << "    <geom name=\"floor\" type=\"plane\" pos=\"0 0 " << num(*s.ground_height)
      << "\" size=\"0 0 1\" material=\"grid\"/>\n";
  }
  load_body(x, s);
  for (int i = 0; i < n; ++i) {
    const std::string rope = s.cable.model == CableModel::rope ? rope_chain(i, s) : "";
    uav_body(x, i, s.uavs[i], uav_pos[i], rope);
  }
  x << "  </worldbody>\n";
  cables(x, s);
  actuators(x, s);
  x << "</mujoco>\n";
  return x.str();
}

std::string single_uav_mjcf(const UavSpec& uav, double timestep) {
  std::ostringstream x;
  header(x, "single_uav", timestep, "RK4");
  x << "  <worldbody>\n"
    << "    <light name=\"sun\" pos=\"0 0 40\" dir=\"0 0 -1\" directional=\"true\"/>\n";
  uav_body(x, 0, uav, {0, 0, 0}, "");
  x << "  </worldbody>\n  <actuator>\n";
  uav_actuators(x, 0, uav);
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

}  // namespace cablesim::models
