// what ffprobe/ffmpeg say about a video file: size, decoded frame count, frame hashes.
#pragma once

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace cablesim::render::test {

// stdout of a shell command
inline std::string run(const std::string& cmd) {
  std::string out;
  if (std::FILE* p = popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
    pclose(p);
  }
  return out;
}

struct VideoInfo {
  int width = 0, height = 0;
  long frames = 0;
  std::string codec, pix_fmt;
};

// counts decoded frames (not the container's claim)
inline VideoInfo probe(const std::string& path) {
  const std::string out = run(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,pix_fmt,nb_read_frames -of default=noprint_wrappers=1 '" +
      path + "'");
  VideoInfo v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), val = line.substr(eq + 1);
    if (key == "width") v.width = std::stoi(val);
    if (key == "height") v.height = std::stoi(val);
    if (key == "nb_read_frames") v.frames = std::stol(val);
    if (key == "codec_name") v.codec = val;
    if (key == "pix_fmt") v.pix_fmt = val;
  }
  return v;
}

// md5 of every decoded frame, in order
inline std::vector<std::string> frame_hashes(const std::string& path) {
  const std::string out = run("ffmpeg -v error -i '" + path + "' -f framemd5 -");
  std::vector<std::string> h;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') h.push_back(line.substr(line.rfind(',') + 1));
  return h;
}

}  // namespace cablesim::render::test
