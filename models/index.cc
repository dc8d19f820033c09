#include "models/index.h"

#include <cmath>
#include <stdexcept>

namespace cablesim::models {

namespace {

int need(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("model has no part named '" + name + "'");
  return id;
}

}  // namespace

ModelIndex ModelIndex::resolve(const mjModel* m, int n) {
  ModelIndex ix;
  ix.load_body = need(m, mjOBJ_BODY, "load");
  ix.load_geom = need(m, mjOBJ_GEOM, "load_geom");
  ix.floor_geom = mj_name2id(m, mjOBJ_GEOM, "floor");
  const bool rope = mj_name2id(m, mjOBJ_BODY, "cable0_seg0") >= 0;
  const bool elastic = mj_name2id(m, mjOBJ_ACTUATOR, "cable0_spring") >= 0;
  ix.cable_kind = rope ? CableKind::rope : elastic ? CableKind::tendon_elastic : CableKind::tendon_rigid;
  for (int i = 0; i < n; ++i) {
    const std::string u = "uav" + std::to_string(i), c = "cable" + std::to_string(i);
    ix.uav_body.push_back(need(m, mjOBJ_BODY, u));
    ix.attach_site.push_back(need(m, mjOBJ_SITE, "attach" + std::to_string(i)));
    ix.uav_site.push_back(need(m, mjOBJ_SITE, u + "_com"));
    std::array<int, 4> r{};
    for (int k = 0; k < 4; ++k) r[k] = need(m, mjOBJ_ACTUATOR, u + "_rotor" + std::to_string(k));
    ix.rotor.push_back(r);
    if (rope) {
      ix.cable_end.push_back(need(m, mjOBJ_EQUALITY, c + "_end"));
      std::vector<int> segs;
      for (int k = 0;; ++k) {
        const int id = mj_name2id(m, mjOBJ_BODY, (c + "_seg" + std::to_string(k)).c_str());
        if (id < 0) break;
        segs.push_back(id);
      }
      ix.rope_segments.push_back(segs);
    } else {
      ix.cable_tendon.push_back(need(m, mjOBJ_TENDON, c));
      if (elastic) ix.cable_spring.push_back(need(m, mjOBJ_ACTUATOR, c + "_spring"));
    }
  }
  return ix;
}

mjModel* compile_mjcf(const std::string& xml) {
  // load through an in-memory file system: nothing touches the disk
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "model.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw std::runtime_error("cannot allocate MuJoCo VFS file");
  }
  const int f = mj_findFileVFS(&vfs, name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[f]));
  char error[1024] = "";
  mjModel* m = mj_loadXML(name, &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  if (!m) throw std::runtime_error(std::string("MuJoCo could not compile the model: ") + error);
  return m;
}

double cable_tension(const mjData* d, const ModelIndex& ix, int i) {
  switch (ix.cable_kind) {
    case CableKind::tendon_elastic:
      return -d->actuator_force[ix.cable_spring[i]];
    case CableKind::tendon_rigid: {
      double t = 0;
      for (int r = 0; r < d->nefc; ++r) {
        if (d->efc_type[r] == mjCNSTR_LIMIT_TENDON && d->efc_id[r] == ix.cable_tendon[i]) t += d->efc_force[r];
      }
      return t;
    }
    case CableKind::rope: {
      double f2 = 0;
      for (int r = 0; r < d->nefc; ++r) {
        if (d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == ix.cable_end[i]) f2 += d->efc_force[r] * d->efc_force[r];
      }
      return std::sqrt(f2);
    }
  }
  return 0;
}

double cable_span(const mjData* d, const ModelIndex& ix, int i) {
  const double* a = d->site_xpos + 3 * ix.attach_site[i];
  const double* u = d->site_xpos + 3 * ix.uav_site[i];
  return std::sqrt((a[0] - u[0]) * (a[0] - u[0]) + (a[1] - u[1]) * (a[1] - u[1]) + (a[2] - u[2]) * (a[2] - u[2]));
}

}  // namespace cablesim::models
