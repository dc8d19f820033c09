#include "render/renderer.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace cablesim::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

// rotor blades turn by this fraction of a half turn per video frame: slow enough to read
// as forward spin (a two-blade propeller repeats every half turn), not a strobe.
constexpr double kBladeHalfTurnsPerFrame = 0.15;

// colours (rgba): load path, ghost alpha, UAV paths cycle through the paper's palette.
constexpr float kLoadPathRgba[4] = {0.85f, 0.10f, 0.10f, 1.0f};
constexpr float kGhostAlpha = 0.28f;
constexpr float kUavRgb[][3] = {{0.85f, 0.20f, 0.75f}, {0.50f, 0.25f, 0.80f},
                                {0.15f, 0.70f, 0.25f}, {1.00f, 0.55f, 0.10f},
                                {0.10f, 0.60f, 0.90f}, {0.60f, 0.45f, 0.25f}};
constexpr int kUavPalette = sizeof(kUavRgb) / sizeof(kUavRgb[0]);

// scene room per predicted path (longer horizons are cut at this many segments)
constexpr int kMaxPathSegments = 200;

// "cable<digits>" exactly (tendon) or "cable<digits>_..." (rope parts); -1 otherwise
int cable_index(const char* name, bool allow_suffix) {
  if (!name || std::strncmp(name, "cable", 5) != 0) return -1;
  const char* p = name + 5;
  if (*p < '0' || *p > '9') return -1;
  int i = 0;
  while (*p >= '0' && *p <= '9') i = 10 * i + (*p++ - '0');
  if (*p == '\0') return i;
  return (allow_suffix && *p == '_') ? i : -1;
}

// world 3x3 (row-major) of quaternion q (w x y z)
void quat_mat(const double q[4], double r[9]) {
  double qn[4] = {q[0], q[1], q[2], q[3]};
  mju_normalize4(qn);
  mju_quat2Mat(r, qn);
}

// OSMesa gives GL entry points by name; glGetString is the only one used directly
using GetStringFn = const unsigned char* (*)(unsigned int);

}  // namespace

std::array<float, 4> tension_colour(double t, const TensionScale& s) {
  if (std::isnan(t)) return {1.0f, 1.0f, 1.0f, 1.0f};
  if (t < s.slack) return {0.55f, 0.55f, 0.55f, 1.0f};
  if (!(s.t_max > s.t_min)) return {0.10f, 0.80f, 0.20f, 1.0f};
  // closeness to the nearer limit: 0 at mid-range, 1 at (or beyond) a limit
  const double half = 0.5 * (s.t_max - s.t_min);
  const double margin = std::min(t - s.t_min, s.t_max - t) / half;
  const double u = 1.0 - std::clamp(margin, 0.0, 1.0);
  // green -> yellow -> red
  const float r = static_cast<float>(std::min(1.0, 2.0 * u));
  const float g = static_cast<float>(0.85 * std::min(1.0, 2.0 * (1.0 - u)));
  return {r, g, 0.10f, 1.0f};
}

void TensionScale::validate() const {
  if (!(slack >= 0.0) || !std::isfinite(slack))
    throw std::invalid_argument("tension scale: slack must be finite and >= 0 N");
  if (!std::isfinite(t_min) || !std::isfinite(t_max))
    throw std::invalid_argument("tension scale: t_min and t_max must be finite");
}

struct Renderer::Impl {
  VideoOptions opt;
  TensionScale tension;
  mjModel* m = nullptr;
  mjData* d = nullptr;

  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> osmesa_buffer;  // rgba window buffer of the context
  mjvScene scn;
  mjvOption vopt;
  mjvCamera cam;
  mjrContext con;
  mjrRect viewport{0, 0, 0, 0};
  std::string gl_renderer;

  std::vector<std::uint8_t> bottom_up;  // rgb as read from OpenGL (bottom row first)
  std::vector<std::uint8_t> frame;      // rgb, top row first

  // model structure
  int load_body = -1;
  std::vector<int> uav_body;
  int ncables = 0;
  std::vector<int> tendon_cable;  // cable index of each tendon, -1 = none
  std::vector<int> geom_cable;    // cable index of each geom (rope parts), -1 = none
  std::vector<int> load_geoms;
  struct Rotor {
    int actuator, site, k;
    double radius;    // m, blade tip
    double lift;      // m, blades above the site along its z
    bool model_disc;  // the model draws the disc
  };
  std::vector<Rotor> rotors;
  int font = mjFONTSCALE_100;

  // overlay text buffers
  char titles[256];
  char values[256];

  long failed_frames = 0;

  bool make_current() {
    return OSMesaMakeCurrent(ctx, osmesa_buffer.data(), GL_UNSIGNED_BYTE, opt.width, opt.height);
  }

  void scan_model();
  void place_camera();
  void decorate(const Overlay& ov);
  void recolour_cables(const Overlay& ov, int nmodel);
  void add_rotors(const Overlay& ov);
  void add_ghost(const Overlay& ov, int nmodel);
  void add_path(const double* pts, int nodes, const float rgba[4]);
  void add_paths(const Overlay& ov);
  void draw_text(const Overlay& ov);
  mjvGeom* add_geom();
  const std::vector<std::uint8_t>& draw(const Overlay& ov);
};

void Renderer::Impl::scan_model() {
  load_body = mj_name2id(m, mjOBJ_BODY, "load");
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "uav%d", i);
    int id = mj_name2id(m, mjOBJ_BODY, name);
    if (id < 0) break;
    uav_body.push_back(id);
  }
  tendon_cable.assign(m->ntendon, -1);
  for (int t = 0; t < m->ntendon; ++t) {
    tendon_cable[t] = cable_index(mj_id2name(m, mjOBJ_TENDON, t), false);
    ncables = std::max(ncables, tendon_cable[t] + 1);
  }
  geom_cable.assign(m->ngeom, -1);
  for (int g = 0; g < m->ngeom; ++g) {
    int c = cable_index(mj_id2name(m, mjOBJ_GEOM, g), true);
    if (c < 0) c = cable_index(mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]), true);
    geom_cable[g] = c;
    ncables = std::max(ncables, c + 1);
    if (load_body >= 0 && m->geom_bodyid[g] == load_body && m->geom_rgba[4 * g + 3] > 0)
      load_geoms.push_back(g);
  }
  // rotors: actuators "uav<i>_rotor<k>" with a site transmission
  for (int a = 0; a < m->nu; ++a) {
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, a);
    int i = -1, k = -1;
    if (!name || std::sscanf(name, "uav%d_rotor%d", &i, &k) != 2) continue;
    if (m->actuator_trntype[a] != mjTRN_SITE) continue;
    const int site = m->actuator_trnid[2 * a];
    const double* sp = m->site_pos + 3 * site;
    const double arm = mju_norm3(sp);
    Rotor r{a, site, k, arm > 1e-3 ? 0.45 * arm : 0.08, 0.0, false};
    // a propeller disc of the model's own (a cylinder over the rotor): blades go on top
    for (int g = 0; g < m->ngeom; ++g) {
      const double* gp = m->geom_pos + 3 * g;
      if (m->geom_bodyid[g] != m->site_bodyid[site] || m->geom_type[g] != mjGEOM_CYLINDER ||
          std::hypot(gp[0] - sp[0], gp[1] - sp[1]) > 0.25 * std::max(arm, 0.04))
        continue;
      r.model_disc = true;
      r.radius = m->geom_size[3 * g];
      r.lift = gp[2] - sp[2] + m->geom_size[3 * g + 1];
    }
    rotors.push_back(r);
  }
}

// eye direction and target per camera mode; follow/top/side frame the load and every UAV
void Renderer::Impl::place_camera() {
  cam.type = mjCAMERA_FREE;
  if (opt.camera == CameraMode::fixed) {
    double f[3];
    for (int k = 0; k < 3; ++k) f[k] = opt.fixed_lookat[k] - opt.fixed_position[k];
    const double dist = mju_norm3(f);
    for (int k = 0; k < 3; ++k) cam.lookat[k] = opt.fixed_lookat[k];
    cam.distance = dist;
    cam.azimuth = std::atan2(f[1], f[0]) * 180.0 / kPi;
    cam.elevation = std::asin(std::clamp(f[2] / dist, -1.0, 1.0)) * 180.0 / kPi;
    return;
  }
  // bounding box of the load and UAV origins, padded by the load's size and a rotor span
  double lo[3] = {mjMAXVAL, mjMAXVAL, mjMAXVAL}, hi[3] = {-mjMAXVAL, -mjMAXVAL, -mjMAXVAL};
  auto include = [&](const double* p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  };
  double pad = 0.5;
  if (load_body >= 0) {
    include(d->xpos + 3 * load_body);
    for (int g : load_geoms) pad = std::max(pad, m->geom_rbound[g]);
  }
  for (int b : uav_body) include(d->xpos + 3 * b);
  if (load_body < 0 && uav_body.empty()) {
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = m->stat.center[k];
    pad = std::max(pad, m->stat.extent);
  }
  double half_diag2 = 0;
  for (int k = 0; k < 3; ++k) {
    cam.lookat[k] = 0.5 * (lo[k] + hi[k]);
    half_diag2 += 0.25 * (hi[k] - lo[k]) * (hi[k] - lo[k]);
  }
  const double radius = pad + std::sqrt(half_diag2);
  // distance at which a sphere of that radius fits the narrower field of view
  const double half_fovy = 0.5 * m->vis.global.fovy * kPi / 180.0;
  const double aspect = static_cast<double>(opt.width) / opt.height;
  const double half_fovx = std::atan(aspect * std::tan(half_fovy));
  cam.distance = 1.1 * radius / std::sin(std::min(half_fovy, half_fovx));
  switch (opt.camera) {
    case CameraMode::top:
      cam.azimuth = 90.0;
      cam.elevation = -90.0;
      break;
    case CameraMode::side:
      cam.azimuth = 90.0;
      cam.elevation = 0.0;
      break;
    default:
      cam.azimuth = opt.azimuth;
      cam.elevation = opt.elevation;
  }
}

mjvGeom* Renderer::Impl::add_geom() {
  if (scn.ngeom >= scn.maxgeom) return nullptr;
  mjvGeom* g = scn.geoms + scn.ngeom++;
  const mjtNum zero3[3] = {0, 0, 0};
  const float white[4] = {1, 1, 1, 1};
  mjv_initGeom(g, mjGEOM_NONE, zero3, zero3, nullptr, white);
  g->category = mjCAT_DECOR;
  g->objtype = mjOBJ_UNKNOWN;
  g->objid = -1;
  g->segid = -1;
  return g;
}

// scene additions after mjv_updateScene: tension colours, rotors, ghost, predicted paths
void Renderer::Impl::decorate(const Overlay& ov) {
  const int nmodel = scn.ngeom;
  recolour_cables(ov, nmodel);
  add_rotors(ov);
  add_ghost(ov, nmodel);
  add_paths(ov);
}

// cables among the first nmodel geoms: recolour by tension, widen to stay at least
// ~2 px thick on screen
void Renderer::Impl::recolour_cables(const Overlay& ov, int nmodel) {
  const double metres_per_px =
      2.0 * cam.distance * std::tan(0.5 * m->vis.global.fovy * kPi / 180.0) / opt.height;
  const float min_radius = static_cast<float>(1.1 * metres_per_px);
  for (int i = 0; i < nmodel; ++i) {
    mjvGeom& g = scn.geoms[i];
    int c = -1;
    if (g.objtype == mjOBJ_TENDON && g.objid >= 0) c = tendon_cable[g.objid];
    if (g.objtype == mjOBJ_GEOM && g.objid >= 0) c = geom_cable[g.objid];
    if (c < 0) continue;
    if (c < static_cast<int>(ov.cable_tension.size())) {
      const auto rgba = tension_colour(ov.cable_tension[c], tension);
      std::copy(rgba.begin(), rgba.end(), g.rgba);
    }
    if (g.type == mjGEOM_CAPSULE || g.type == mjGEOM_CYLINDER) {
      g.size[0] = std::max(g.size[0], min_radius);
      g.size[1] = std::max(g.size[1], min_radius);
    }
  }
}

// rotors: a translucent disc and a two-blade propeller turning with time
void Renderer::Impl::add_rotors(const Overlay& ov) {
  for (const Rotor& r : rotors) {
    const double f = r.actuator < static_cast<int>(ov.rotor_thrust.size())
                         ? ov.rotor_thrust[r.actuator] : 1.0;
    const bool spinning = !(f <= 0.0);  // unknown (NaN) thrust counts as spinning
    const double* rs = d->site_xmat + 9 * r.site;
    double p[3];
    for (int k = 0; k < 3; ++k) p[k] = d->site_xpos[3 * r.site + k] + r.lift * rs[3 * k + 2];
    // diagonal rotors turn the same way: k = 0, 2 counter-clockwise about body z
    const double dir = (r.k % 2 == 0) ? 1.0 : -1.0;
    const double phi = spinning
        ? dir * kBladeHalfTurnsPerFrame * kPi * opt.fps * ov.time + 0.7 * r.k : 0.7 * r.k;
    const double c = std::cos(phi), s = std::sin(phi);
    const double rz[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    double rb[9];
    mju_mulMatMat(rb, rs, rz, 3, 3, 3);
    if (spinning && !r.model_disc) {
      if (mjvGeom* g = add_geom()) {
        // mjv_initGeom takes model-style sizes: cylinder = (radius, half height)
        const mjtNum size[3] = {r.radius, 0.003, 0};
        const float rgba[4] = {0.35f, 0.35f, 0.38f, 0.35f};
        mjv_initGeom(g, mjGEOM_CYLINDER, size, p, rs, rgba);
      }
    }
    if (mjvGeom* g = add_geom()) {
      const mjtNum size[3] = {0.95 * r.radius, 0.09 * r.radius, 0.004};
      const float rgba[4] = {0.12f, 0.12f, 0.12f, 1.0f};
      mjv_initGeom(g, mjGEOM_BOX, size, p, rb, rgba);
    }
  }
}

// reference pose: translucent copy of the load's geoms among the first nmodel
void Renderer::Impl::add_ghost(const Overlay& ov, int nmodel) {
  if (!ov.has_reference || load_body < 0) return;
  double rref[9];
  quat_mat(ov.ref_quaternion.data(), rref);
  // body origin = CoM reference - R_ref * CoM offset (body_ipos)
  double off[3], origin[3];
  mju_mulMatVec(off, rref, m->body_ipos + 3 * load_body, 3, 3);
  for (int k = 0; k < 3; ++k) origin[k] = ov.ref_position[k] - off[k];
  for (int i = 0; i < nmodel; ++i) {
    const mjvGeom src = scn.geoms[i];
    if (src.objtype != mjOBJ_GEOM || src.objid < 0 || m->geom_bodyid[src.objid] != load_body)
      continue;
    mjvGeom* g = add_geom();
    if (!g) break;
    *g = src;
    g->category = mjCAT_DECOR;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    g->segid = -1;
    g->label[0] = '\0';
    g->rgba[3] = kGhostAlpha;
    double rg[9], rw[9], pg[3];
    quat_mat(m->geom_quat + 4 * src.objid, rg);
    mju_mulMatMat(rw, rref, rg, 3, 3, 3);
    mju_mulMatVec(pg, rref, m->geom_pos + 3 * src.objid, 3, 3);
    for (int k = 0; k < 3; ++k) g->pos[k] = static_cast<float>(origin[k] + pg[k]);
    for (int k = 0; k < 9; ++k) g->mat[k] = static_cast<float>(rw[k]);
  }
}

// a predicted path: line segments between consecutive nodes
void Renderer::Impl::add_path(const double* pts, int nodes, const float rgba[4]) {
  for (int k = 0; k + 1 < nodes; ++k) {
    mjvGeom* g = add_geom();
    if (!g) return;
    const mjtNum zero3[3] = {0, 0, 0};
    mjv_initGeom(g, mjGEOM_LINE, zero3, zero3, nullptr, rgba);
    const double* a = pts + 3 * k;
    const double* b = pts + 3 * (k + 1);
    mjv_makeConnector(g, mjGEOM_LINE, 3.0, a[0], a[1], a[2], b[0], b[1], b[2]);
  }
}

// predicted paths of the load and of every UAV
void Renderer::Impl::add_paths(const Overlay& ov) {
  const int nodes = ov.path_nodes;
  if (nodes > 1 && static_cast<int>(ov.load_path.size()) >= 3 * nodes)
    add_path(ov.load_path.data(), nodes, kLoadPathRgba);
  if (nodes > 1) {
    const int nuav = static_cast<int>(ov.uav_path.size()) / (3 * nodes);
    for (int i = 0; i < nuav; ++i) {
      const float* c = kUavRgb[i % kUavPalette];
      const float rgba[4] = {c[0], c[1], c[2], 1.0f};
      add_path(ov.uav_path.data() + 3 * nodes * i, nodes, rgba);
    }
  }
}

// time, pose error and smallest constraint margin, top left
void Renderer::Impl::draw_text(const Overlay& ov) {
  int nt = std::snprintf(titles, sizeof(titles), "time");
  int nv = std::snprintf(values, sizeof(values), "%.2f s", ov.time);
  if (!std::isnan(ov.pos_err) || !std::isnan(ov.att_err_deg)) {
    nt += std::snprintf(titles + nt, sizeof(titles) - nt, "\npose error");
    if (std::isnan(ov.att_err_deg))
      nv += std::snprintf(values + nv, sizeof(values) - nv, "\n%.3f m", ov.pos_err);
    else if (std::isnan(ov.pos_err))
      nv += std::snprintf(values + nv, sizeof(values) - nv, "\n%.1f deg", ov.att_err_deg);
    else
      nv += std::snprintf(values + nv, sizeof(values) - nv, "\n%.3f m  %.1f deg", ov.pos_err,
                          ov.att_err_deg);
  }
  if (!std::isnan(ov.margin_min)) {
    std::snprintf(titles + nt, sizeof(titles) - nt, "\nmin margin");
    std::snprintf(values + nv, sizeof(values) - nv, "\n%.3f", ov.margin_min);
  }
  mjr_overlay(mjFONT_SHADOW, mjGRID_TOPLEFT, viewport, titles, values, &con);
}

const std::vector<std::uint8_t>& Renderer::Impl::draw(const Overlay& ov) {
  // (cannot fail once the constructor made the context current; counted, never thrown)
  if (!make_current()) {
    ++failed_frames;
    return frame;
  }
  // positions, tendon paths, lights from qpos alone
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_camlight(m, d);
  mj_tendon(m, d);
  place_camera();
  mjv_updateScene(m, d, &vopt, nullptr, &cam, mjCAT_ALL, &scn);
  decorate(ov);
  mjr_render(viewport, &scn, &con);
  draw_text(ov);
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &con);
  // flip to top row first
  const std::size_t row = 3 * static_cast<std::size_t>(opt.width);
  for (int y = 0; y < opt.height; ++y)
    std::memcpy(frame.data() + row * y, bottom_up.data() + row * (opt.height - 1 - y), row);
  return frame;
}

Renderer::Renderer(const mjModel* model, const VideoOptions& opt, const TensionScale& tension)
    : impl_(std::make_unique<Impl>()) {
  opt.validate();
  tension.validate();
  if (!model) throw std::invalid_argument("render: null model");
  Impl& r = *impl_;
  r.opt = opt;
  r.tension = tension;

  // private model copy sized for the offscreen buffer
  r.m = mj_copyModel(nullptr, model);
  r.m->vis.global.offwidth = opt.width;
  r.m->vis.global.offheight = opt.height;
  r.m->vis.quality.offsamples = opt.samples;
  // llvmpipe is bound by triangle setup: coarse builtin meshes (boxes of 12 triangles) and
  // plane grids; a shadow map only when asked for (it is cleared and drawn every frame)
  r.m->vis.quality.numslices = std::min(r.m->vis.quality.numslices, 16);
  r.m->vis.quality.numstacks = std::min(r.m->vis.quality.numstacks, 8);
  r.m->vis.quality.numquads = 1;
  r.m->vis.quality.shadowsize = opt.shadows ? std::min(r.m->vis.quality.shadowsize, 2048) : 0;
  for (int g = 0; g < r.m->ngeom; ++g)
    if (r.m->geom_type[g] == mjGEOM_PLANE) {
      // an infinite plane is drawn as a fine grid out to the far plane: make it a finite
      // 200 m square of 20 x 20 quads (the texture repeats per metre all the same)
      mjtNum* size = r.m->geom_size + 3 * g;
      if (size[0] <= 0 || size[1] <= 0) size[0] = size[1] = 100.0;
      size[2] = std::max(size[2], 0.1 * std::max(size[0], size[1]));
    }
  r.d = mj_makeData(r.m);
  r.scan_model();

  // llvmpipe: Mesa picks the gallium driver when the first context is made
  setenv("GALLIUM_DRIVER", "llvmpipe", 1);
  r.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.ctx) {
    mj_deleteData(r.d);
    mj_deleteModel(r.m);
    throw std::runtime_error("render: OSMesaCreateContextExt failed");
  }
  r.osmesa_buffer.assign(4 * static_cast<std::size_t>(opt.width) * opt.height, 0);
  if (!r.make_current()) {
    OSMesaDestroyContext(r.ctx);
    mj_deleteData(r.d);
    mj_deleteModel(r.m);
    throw std::runtime_error("render: OSMesaMakeCurrent failed");
  }
  auto get_string = reinterpret_cast<GetStringFn>(OSMesaGetProcAddress("glGetString"));
  const unsigned char* name = get_string ? get_string(0x1F01 /* GL_RENDERER */) : nullptr;
  r.gl_renderer = name ? reinterpret_cast<const char*>(name) : "unknown";

  mjv_defaultOption(&r.vopt);
  mjv_defaultCamera(&r.cam);
  mjv_defaultScene(&r.scn);
  mjr_defaultContext(&r.con);
  // scene room: model geoms, tendon segments, rotors (2 each), ghost, paths
  // (a slack limited tendon is drawn as a sagging chain of up to ~40 capsules)
  const int maxgeom = r.m->ngeom + 2 * r.m->nwrap + 48 * r.m->ntendon + 2 * r.m->nu +
                      static_cast<int>(r.load_geoms.size()) +
                      (1 + static_cast<int>(r.uav_body.size())) * kMaxPathSegments + 64;
  mjv_makeScene(r.m, &r.scn, maxgeom);
  r.scn.flags[mjRND_SHADOW] = opt.shadows ? 1 : 0;
  r.font = opt.height >= 1000 ? mjFONTSCALE_200 : opt.height >= 700 ? mjFONTSCALE_150
                                                                     : mjFONTSCALE_100;
  mjr_makeContext(r.m, &r.con, r.font);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  if (r.con.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&r.con);
    mjv_freeScene(&r.scn);
    OSMesaDestroyContext(r.ctx);
    mj_deleteData(r.d);
    mj_deleteModel(r.m);
    throw std::runtime_error("render: no offscreen framebuffer in the OSMesa context");
  }
  r.viewport = mjr_maxViewport(&r.con);
  r.bottom_up.assign(3 * static_cast<std::size_t>(opt.width) * opt.height, 0);
  r.frame.assign(r.bottom_up.size(), 0);
}

Renderer::~Renderer() {
  Impl& r = *impl_;
  r.make_current();
  mjr_freeContext(&r.con);
  mjv_freeScene(&r.scn);
  OSMesaDestroyContext(r.ctx);
  mj_deleteData(r.d);
  mj_deleteModel(r.m);
}

const std::vector<std::uint8_t>& Renderer::render(const mjData* src, const Overlay& ov) {
  Impl& r = *impl_;
  mju_copy(r.d->qpos, src->qpos, r.m->nq);
  mju_copy(r.d->mocap_pos, src->mocap_pos, 3 * r.m->nmocap);
  mju_copy(r.d->mocap_quat, src->mocap_quat, 4 * r.m->nmocap);
  return r.draw(ov);
}

const std::vector<std::uint8_t>& Renderer::render_qpos(const double* qpos, const Overlay& ov) {
  Impl& r = *impl_;
  mju_copy(r.d->qpos, qpos, r.m->nq);
  return r.draw(ov);
}

bool Renderer::project(const double p[3], double* column, double* row) const {
  const Impl& r = *impl_;
  const mjvGLCamera c = mjv_averageCamera(r.scn.camera, r.scn.camera + 1);
  double fwd[3], up[3], right[3], rel[3];
  for (int k = 0; k < 3; ++k) {
    fwd[k] = c.forward[k];
    up[k] = c.up[k];
    rel[k] = p[k] - c.pos[k];
  }
  mju_cross(right, fwd, up);
  const double z = mju_dot3(rel, fwd);
  if (z <= 0) return false;
  // point on the near plane, then normalised device coordinates
  const double xn = mju_dot3(rel, right) * c.frustum_near / z;
  const double yn = mju_dot3(rel, up) * c.frustum_near / z;
  const double half_h = 0.5 * (c.frustum_top - c.frustum_bottom);
  const double half_w = half_h * r.opt.width / r.opt.height;
  const double ndc_x = (xn - c.frustum_center) / half_w;
  const double ndc_y = (yn - 0.5 * (c.frustum_top + c.frustum_bottom)) / half_h;
  *column = 0.5 * (ndc_x + 1.0) * r.opt.width;
  *row = 0.5 * (1.0 - ndc_y) * r.opt.height;
  return true;
}

long Renderer::failed_frames() const { return impl_->failed_frames; }
int Renderer::width() const { return impl_->opt.width; }
int Renderer::height() const { return impl_->opt.height; }
int Renderer::num_uavs() const { return static_cast<int>(impl_->uav_body.size()); }
int Renderer::num_cables() const { return impl_->ncables; }
const std::string& Renderer::gl_renderer() const { return impl_->gl_renderer; }

}  // namespace cablesim::render
