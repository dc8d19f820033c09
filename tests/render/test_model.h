// a small hand-written cablesim-style MJCF for render tests: a box load, n quadrotors on
// spatial tendons "cable<i>", rotor actuators "uav<i>_rotor<k>" on sites.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace cablesim::render::test {

// load centre at (0, 0, 1); attach points at radius 0.5 m; UAVs 2 m out and up the cable
inline std::string test_mjcf(int n, bool floor = true) {
  const double pi = 3.14159265358979323846;
  std::string x = R"(<mujoco model="render_test">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <worldbody>
    <light pos="0 0 12" dir="0 0 -1" directional="true"/>
)";
  if (floor) x += "    <geom name=\"floor\" type=\"plane\" size=\"30 30 0.5\" rgba=\"0.35 0.38 0.42 1\"/>\n";
  x += R"(    <body name="load" pos="0 0 1">
      <freejoint/>
      <inertial pos="0.05 0 0" mass="4" diaginertia="0.4 0.4 0.7"/>
      <geom name="load_geom" type="box" size="0.5 0.5 0.1" rgba="1 0.45 0 1" contype="0" conaffinity="0"/>
)";
  char buf[512];
  for (int i = 0; i < n; ++i) {
    const double th = 2 * pi * i / n;
    std::snprintf(buf, sizeof(buf), "      <site name=\"attach%d\" pos=\"%.4f %.4f 0.1\" size=\"0.02\"/>\n",
                  i, 0.5 * std::cos(th), 0.5 * std::sin(th));
    x += buf;
  }
  x += "    </body>\n";
  for (int i = 0; i < n; ++i) {
    const double th = 2 * pi * i / n;
    // hook 2 m from the attach point, tilted 30 deg outwards; the UAV centre 3 cm above it
    const double r = 0.5 + 2.0 * std::sin(pi / 6), z = 1.1 + 2.0 * std::cos(pi / 6) + 0.03;
    std::snprintf(buf, sizeof(buf),
                  "    <body name=\"uav%d\" pos=\"%.4f %.4f %.4f\">\n      <freejoint/>\n"
                  "      <geom type=\"box\" size=\"0.08 0.08 0.03\" mass=\"0.6\" rgba=\"0.2 0.2 0.25 1\" contype=\"0\" conaffinity=\"0\"/>\n"
                  "      <geom type=\"box\" size=\"0.2 0.015 0.01\" euler=\"0 0 45\" mass=\"0.2\" rgba=\"0.2 0.2 0.25 1\" contype=\"0\" conaffinity=\"0\"/>\n"
                  "      <geom type=\"box\" size=\"0.2 0.015 0.01\" euler=\"0 0 -45\" mass=\"0.2\" rgba=\"0.2 0.2 0.25 1\" contype=\"0\" conaffinity=\"0\"/>\n"
                  "      <site name=\"uav%d_hook\" pos=\"0 0 -0.03\" size=\"0.01\"/>\n",
                  i, r * std::cos(th), r * std::sin(th), z, i);
    x += buf;
    for (int k = 0; k < 4; ++k) {
      const double a = pi / 4 + k * pi / 2;
      std::snprintf(buf, sizeof(buf), "      <site name=\"uav%d_rotor%d\" pos=\"%.4f %.4f 0.02\" size=\"0.01\"/>\n",
                    i, k, 0.2 * std::cos(a), 0.2 * std::sin(a));
      x += buf;
    }
    x += "    </body>\n";
  }
  x += "  </worldbody>\n  <tendon>\n";
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof(buf),
                  "    <spatial name=\"cable%d\" limited=\"true\" range=\"0 1.999\" width=\"0.005\">"
                  "<site site=\"uav%d_hook\"/><site site=\"attach%d\"/></spatial>\n", i, i, i);
    x += buf;
  }
  x += "  </tendon>\n  <actuator>\n";
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 4; ++k) {
      std::snprintf(buf, sizeof(buf),
                    "    <motor name=\"uav%d_rotor%d\" site=\"uav%d_rotor%d\" gear=\"0 0 1 0 0 %s0.016\" ctrlrange=\"0 12\" ctrllimited=\"true\"/>\n",
                    i, k, i, k, k % 2 == 0 ? "-" : "");
      x += buf;
    }
  x += "  </actuator>\n</mujoco>\n";
  return x;
}

// compiles an MJCF string (through a virtual file); throws on errors
inline mjModel* load_model(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_makeEmptyFileVFS(&vfs, "model.xml", static_cast<int>(xml.size()));
  const int f = mj_findFileVFS(&vfs, "model.xml");
  std::memcpy(vfs.filedata[f], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML("model.xml", &vfs, err, sizeof(err));
  mj_deleteVFS(&vfs);
  if (!m) throw std::runtime_error(std::string("test model: ") + err);
  return m;
}

}  // namespace cablesim::render::test
