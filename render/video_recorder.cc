#include "render/video_recorder.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cablesim::render {

namespace {

int find(const std::vector<std::string>& cols, const std::string& name) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return static_cast<int>(i);
  return -1;
}

// first of three consecutive columns prefix_px, prefix_py, prefix_pz; -1 if any is absent
int find_xyz(const std::vector<std::string>& cols, const std::string& prefix) {
  const int x = find(cols, prefix + "_px");
  if (x < 0 || find(cols, prefix + "_py") != x + 1 || find(cols, prefix + "_pz") != x + 2)
    return -1;
  return x;
}

double at(const double* row, int col) { return col >= 0 ? row[col] : kUnknown; }

}  // namespace

OverlayColumns::OverlayColumns(const mjModel* m, int num_uavs, int num_cables,
                               const std::vector<std::string>& log,
                               const std::vector<std::string>& pred, bool report_missing)
    : pred_width_(static_cast<int>(pred.size())) {
  auto missing = [&](const char* what, const char* effect) {
    if (report_missing) std::fprintf(stderr, "render: no %s in the log: %s\n", what, effect);
  };
  if (!log.empty()) {
    pos_err_ = find(log, "pos_err");
    att_err_ = find(log, "att_err_deg");
    margin_ = find(log, "margin_min");
    if (pos_err_ < 0 && att_err_ < 0) missing("pos_err/att_err_deg", "no pose error shown");
    if (margin_ < 0) missing("margin_min", "no constraint margin shown");
    bool any = false;
    for (int i = 0; i < num_cables; ++i) {
      tension_.push_back(find(log, "cable" + std::to_string(i) + "_tension"));
      any = any || tension_.back() >= 0;
    }
    if (!any) {
      tension_.clear();
      if (num_cables > 0) missing("cable<i>_tension", "cables keep their model colour");
    }
    any = false;
    for (int a = 0; a < m->nu; ++a) {
      const char* name = mj_id2name(m, mjOBJ_ACTUATOR, a);
      rotor_.push_back(name ? find(log, name) : -1);
      any = any || rotor_.back() >= 0;
    }
    if (!any) rotor_.clear();
    static const char* ref[7] = {"ref_px", "ref_py", "ref_pz", "ref_qw",
                                 "ref_qx", "ref_qy", "ref_qz"};
    bool all = true;
    for (int k = 0; k < 7; ++k) {
      ref_[k] = find(log, ref[k]);
      all = all && ref_[k] >= 0;
    }
    if (!all) {
      for (int& r : ref_) r = -1;
      missing("ref_px..ref_qz", "no reference ghost");
    }
  }
  if (!pred.empty()) {
    load_pred_ = find_xyz(pred, "load");
    bool all = true;
    for (int i = 0; i < num_uavs; ++i) {
      uav_pred_.push_back(find_xyz(pred, "uav" + std::to_string(i)));
      all = all && uav_pred_.back() >= 0;
    }
    if (!all) {
      uav_pred_.clear();
      missing("uav<i>_px.._pz predictions", "no predicted UAV paths");
    }
    if (load_pred_ < 0) missing("load_px.._pz predictions", "no predicted load path");
  }
}

void OverlayColumns::fill_log(const double* row, Overlay& ov) const {
  ov.pos_err = at(row, pos_err_);
  ov.att_err_deg = at(row, att_err_);
  ov.margin_min = at(row, margin_);
  ov.cable_tension.resize(tension_.size());
  for (std::size_t i = 0; i < tension_.size(); ++i) ov.cable_tension[i] = at(row, tension_[i]);
  ov.rotor_thrust.resize(rotor_.size());
  for (std::size_t a = 0; a < rotor_.size(); ++a) ov.rotor_thrust[a] = at(row, rotor_[a]);
  ov.has_reference = ref_[0] >= 0;
  if (ov.has_reference) {
    for (int k = 0; k < 3; ++k) ov.ref_position[k] = row[ref_[k]];
    for (int k = 0; k < 4; ++k) ov.ref_quaternion[k] = row[ref_[3 + k]];
  }
}

void OverlayColumns::fill_prediction(const double* rows, int nodes, Overlay& ov) const {
  ov.path_nodes = nodes;
  ov.load_path.resize(load_pred_ >= 0 ? 3 * nodes : 0);
  ov.uav_path.resize(3 * nodes * uav_pred_.size());
  for (int k = 0; k < nodes; ++k) {
    const double* row = rows + static_cast<std::size_t>(pred_width_) * k;
    for (int c = 0; c < 3; ++c) {
      if (load_pred_ >= 0) ov.load_path[3 * k + c] = row[load_pred_ + c];
      for (std::size_t i = 0; i < uav_pred_.size(); ++i)
        ov.uav_path[3 * (nodes * i + k) + c] = row[uav_pred_[i] + c];
    }
  }
}

VideoRecorder::VideoRecorder(const mjModel* m, const VideoOptions& opt,
                             const TensionScale& tension, const std::string& path,
                             double duration, const std::vector<std::string>& log_columns,
                             const std::vector<std::string>& prediction_columns)
    : renderer_(m, opt, tension),
      encoder_(path, opt.width, opt.height, opt.fps, opt.crf, opt.preset),
      columns_(m, renderer_.num_uavs(), renderer_.num_cables(), log_columns,
               prediction_columns, true),
      fps_(opt.fps),
      total_frames_(std::lround(duration * opt.fps)),
      nq_(m->nq),
      qpos_(m->nq, 0.0) {
  if (!(duration > 0) || !std::isfinite(duration))
    throw std::invalid_argument("video recorder: duration must be > 0 s");
}

void VideoRecorder::set_prediction(const double* rows, int nodes) {
  if (nodes < 0) nodes = 0;
  columns_.fill_prediction(rows, nodes, prediction_);
}

// renders frames j with j/fps <= t_last (the buffered sample is nearest to them)
EncodeStatus VideoRecorder::emit_until(double t_last) {
  while (status_ == EncodeStatus::ok && next_frame_ < total_frames_ &&
         static_cast<double>(next_frame_) / fps_ <= t_last) {
    const auto& rgb = renderer_.render_qpos(qpos_.data(), sample_);
    if (on_frame) on_frame(next_frame_, t_sample_, rgb);
    status_ = encoder_.write(rgb.data());
    ++next_frame_;
  }
  return status_;
}

EncodeStatus VideoRecorder::add_sample(double t, const double* qpos, const double* log_row) {
  if (have_sample_) {
    emit_until(0.5 * (t_sample_ + t));
    dt_sample_ = t - t_sample_;
  }
  have_sample_ = true;
  t_sample_ = t;
  for (int i = 0; i < nq_; ++i) qpos_[i] = qpos[i];
  sample_.time = t;
  if (log_row) columns_.fill_log(log_row, sample_);
  sample_.path_nodes = prediction_.path_nodes;
  sample_.load_path = prediction_.load_path;
  sample_.uav_path = prediction_.uav_path;
  return status_;
}

int VideoRecorder::finish() {
  if (have_sample_) {
    // frames before the next (unlogged) sample would have been taken
    const double span = dt_sample_ > 0 ? dt_sample_ : 0.5 / fps_;
    emit_until(std::nextafter(t_sample_ + span, -1e300));
    have_sample_ = false;
  }
  return encoder_.finish();
}

}  // namespace cablesim::render
