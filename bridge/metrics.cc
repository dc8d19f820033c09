#include "bridge/metrics.h"

#include <algorithm>
#include <limits>

namespace cablesim::bridge {

double point_segment_distance(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - x).norm();
}

Truth TruthMetrics::make_truth() const {
  const size_t n = ix_.n_uavs();
  Truth t;
  t.tension.resize(n);
  t.thrust.resize(n);
  t.s_z.resize(n);
  t.sigma.resize(n);
  t.distance.resize(n * n);
  t.span.resize(n);
  t.slack.resize(n);
  return t;
}

void TruthMetrics::compute(const mjData* d, const Measurement& meas, const Vec3& ref_p, const Vec4& ref_q,
                           Truth& out) const {
  const int n = ix_.n_uavs();
  const Mat3 R = quat_to_rot(meas.load.q);
  for (int i = 0; i < n; ++i) {
    const CableState& c = meas.cables[i];
    out.tension[i] = models::cable_tension(d, ix_, i);
    out.slack[i] = out.tension[i] < kSlackTension;
    out.span[i] = c.span;
    double f = 0;
    for (int k = 0; k < 4; ++k) f += d->actuator_force[ix_.rotor[i][k]];
    out.thrust[i] = f;
    const Vec3 z = quat_to_rot(meas.uavs[i].q).col(2);
    out.sigma[i] = f * z.dot(c.s);
    out.s_z[i] = (R.transpose() * c.s).z();
  }
  // UAV i against the straight segment of cable j (UAV j to its attach point)
  out.distance_min = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double dij = 0;
      if (i != j) {
        const Vec3& pj = meas.uavs[j].p;
        dij = point_segment_distance(meas.uavs[i].p, pj, pj + meas.cables[j].span * meas.cables[j].s);
        out.distance_min = std::min(out.distance_min, dij);
      }
      out.distance[i * n + j] = dij;
    }
  }
  out.position_error = (meas.load.p - ref_p).norm();
  out.attitude_error = quat_angle(meas.load.q, ref_q);
}

}  // namespace cablesim::bridge
