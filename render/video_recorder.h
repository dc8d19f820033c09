// a run's video from its log samples: frame j (time j/fps, j < duration*fps) shows the log
// sample nearest in time (ties: the earlier one). the simulation feeds samples as it logs
// them; render_run() feeds the same samples from the run folder, so both give the same
// frames as long as qpos is logged with round-trip precision (%.17g).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/overlay.h"
#include "render/renderer.h"
#include "render/video_encoder.h"
#include "render/video_options.h"

namespace cablesim::render {

// where the Overlay's fields sit in a log.csv row and a prediction.csv row.
// columns that are absent leave their overlay part out (reported once on stderr).
class OverlayColumns {
 public:
  // log columns: t, pos_err, att_err_deg, margin_min, cable<i>_tension,
  //   <actuator name> (rotor thrust, N), ref_px..ref_pz, ref_qw..ref_qz.
  // prediction columns: load_px.._pz, uav<i>_px.._pz (world, m), one row per node.
  OverlayColumns(const mjModel* m, int num_uavs, int num_cables,
                 const std::vector<std::string>& log_columns,
                 const std::vector<std::string>& prediction_columns, bool report_missing);
  // annotations of one log row (time is set by the caller)
  void fill_log(const double* row, Overlay& ov) const;
  // predicted paths from `nodes` consecutive prediction rows
  void fill_prediction(const double* rows, int nodes, Overlay& ov) const;

 private:
  int pos_err_ = -1, att_err_ = -1, margin_ = -1;
  std::vector<int> tension_;   // per cable
  std::vector<int> rotor_;     // per actuator
  int ref_[7] = {-1, -1, -1, -1, -1, -1, -1};
  int load_pred_ = -1;         // first of 3 columns
  std::vector<int> uav_pred_;  // per UAV, first of 3 columns
  int pred_width_ = 0;
};

class VideoRecorder {
 public:
  // starts the encoder for path; duration (s) fixes the frame count round(duration*fps).
  // throws like Renderer and VideoEncoder.
  VideoRecorder(const mjModel* m, const VideoOptions& opt, const TensionScale& tension,
                const std::string& path, double duration,
                const std::vector<std::string>& log_columns,
                const std::vector<std::string>& prediction_columns = {});

  // the prediction of the latest NMPC solve: `nodes` rows of prediction.csv (without
  // changing column order). it applies to samples added after this call: call it before
  // add_sample() of the same instant.
  void set_prediction(const double* rows, int nodes);
  // one log sample at time t (s): qpos (nq values) and its log.csv row (nullptr = no
  // annotations). renders and encodes the frames this sample is nearest to.
  EncodeStatus add_sample(double t, const double* qpos, const double* log_row);
  // renders the frames up to one sample interval after the last sample, closes the video;
  // returns ffmpeg's exit status (0 = complete)
  int finish();

  long frames() const { return next_frame_; }
  long total_frames() const { return total_frames_; }
  const Renderer& renderer() const { return renderer_; }
  // called with every frame before it is encoded: index j, time of the sample it shows (s),
  // rgb (top row first)
  std::function<void(long, double, const std::vector<std::uint8_t>&)> on_frame;

 private:
  EncodeStatus emit_until(double t_last);
  Renderer renderer_;
  VideoEncoder encoder_;
  OverlayColumns columns_;
  int fps_;
  long total_frames_;
  long next_frame_ = 0;
  int nq_;
  // the buffered sample, rendered once the next sample shows which frames are nearest to it
  bool have_sample_ = false;
  double t_sample_ = 0, dt_sample_ = 0;
  std::vector<double> qpos_;
  Overlay sample_;
  Overlay prediction_;  // path fields of the latest prediction
  EncodeStatus status_ = EncodeStatus::ok;
};

}  // namespace cablesim::render
