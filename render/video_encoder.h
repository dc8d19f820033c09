// H.264 MP4 encoding through a pipe to the ffmpeg binary (libx264, yuv420p).
#pragma once

#include <cstdint>
#include <string>

namespace cablesim::render {

enum class EncodeStatus {
  ok = 0,
  pipe_closed,     // ffmpeg stopped reading (it failed; see its stderr)
  finished,        // write after finish()
};

class VideoEncoder {
 public:
  // starts `ffmpeg` (found on PATH) writing path. width and height even (pixels), fps >= 1.
  // throws std::invalid_argument for bad sizes, std::runtime_error if ffmpeg cannot start.
  VideoEncoder(const std::string& path, int width, int height, int fps, int crf = 23,
               const std::string& preset = "veryfast");
  // finishes the video if finish() was not called
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // one frame: width*height*3 bytes RGB, top row first
  EncodeStatus write(const std::uint8_t* rgb);
  // closes the pipe and waits for ffmpeg; returns its exit status (0 = video complete,
  // -1 = it did not exit normally). later calls return the same value.
  int finish();

  long frames_written() const { return frames_; }

 private:
  int width_, height_;
  int fd_ = -1;      // write end of the pipe
  int pid_ = -1;     // ffmpeg process
  int status_ = 0;
  bool done_ = false;
  long frames_ = 0;
};

}  // namespace cablesim::render
