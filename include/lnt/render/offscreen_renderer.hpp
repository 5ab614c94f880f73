// Offscreen rendering of a MuJoCo model without a display: an EGL context on
// Mesa's surfaceless platform (software rendering works), MuJoCo's renderer
// into its offscreen buffer, pixels read back as RGB rows, top row first.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lnt/core/mujoco_fwd.hpp"

namespace lnt {

class OffscreenRenderer {
 public:
  // Creates the GL context and MuJoCo's render context for `model` at
  // width x height; throws UserError when no EGL display or context can be had.
  // The model's offscreen buffer size is raised to fit.
  OffscreenRenderer(mjModel* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Draw `data` from the model's first camera (a free camera if it has none),
  // with `title` and `subtitle` in the top-left corner, into `rgb`
  // (width * height * 3 bytes, top row first).
  void render(mjData* data, const std::string& title, const std::string& subtitle, std::vector<uint8_t>& rgb);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mjModel* model_;
  int width_, height_;
};

// RGB frames streamed through Debian's ffmpeg into an MP4 video (.mp4,
// H.264) or a single PNG image (.png, the first frame). Throws UserError when
// ffmpeg is missing or fails.
class FrameWriter {
 public:
  FrameWriter(const std::string& path, int width, int height, double fps);
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;
  // Append one frame of width * height * 3 bytes, top row first.
  void add(const std::vector<uint8_t>& rgb);
  // Finish the file; throws if ffmpeg failed.
  void close();

 private:
  std::string path_;
  size_t frame_bytes_;
  void* pipe_ = nullptr;  // FILE*
  bool failed_ = false;
};

// Frames side by side: n images of width x height become one of (n * width) x height.
std::vector<uint8_t> side_by_side(const std::vector<std::vector<uint8_t>>& frames, int width, int height);

}  // namespace lnt
