// EGL (surfaceless) context, MuJoCo scene and offscreen render, and the
// ffmpeg pipe that turns frames into MP4 or PNG files.
#include "lnt/render/offscreen_renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "lnt/core/error.hpp"

namespace lnt {

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext gl;
  bool made = false;
};

namespace {

EGLDisplay open_display() {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display) {
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
  throw UserError("render: no EGL display (install libegl-mesa0 and libgl1-mesa-dri)");
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(mjModel* model, int width, int height)
    : impl_(std::make_unique<Impl>()), model_(model), width_(width), height_(height) {
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    throw UserError("render: width and height must be in [16, 4096]");
  Impl& r = *impl_;
  r.display = open_display();
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(r.display, attributes, &config, 1, &count) || count < 1)
    throw UserError("render: no EGL configuration for OpenGL rendering");
  eglBindAPI(EGL_OPENGL_API);
  r.context = eglCreateContext(r.display, config, EGL_NO_CONTEXT, nullptr);
  if (r.context == EGL_NO_CONTEXT) throw UserError("render: cannot create an OpenGL context through EGL");
  if (!eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, r.context))
    throw UserError("render: cannot make the EGL context current");

  model->vis.global.offwidth = std::max(model->vis.global.offwidth, width);
  model->vis.global.offheight = std::max(model->vis.global.offheight, height);
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.gl);
  mjv_makeScene(model, &r.scene, 2000);
  mjr_makeContext(model, &r.gl, mjFONTSCALE_150);
  r.made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.gl);
  if (model->ncam > 0) {
    r.camera.type = mjCAMERA_FIXED;
    r.camera.fixedcamid = 0;
  } else {
    mjv_defaultFreeCamera(model, &r.camera);
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& r = *impl_;
  if (r.made) {
    mjr_freeContext(&r.gl);
    mjv_freeScene(&r.scene);
  }
  if (r.display != EGL_NO_DISPLAY) {
    eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (r.context != EGL_NO_CONTEXT) eglDestroyContext(r.display, r.context);
    eglTerminate(r.display);
  }
}

void OffscreenRenderer::render(mjData* data, const std::string& title, const std::string& subtitle,
                               std::vector<uint8_t>& rgb) {
  Impl& r = *impl_;
  const mjrRect viewport{0, 0, width_, height_};
  mjv_updateScene(model_, data, &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  mjr_render(viewport, &r.scene, &r.gl);
  if (!title.empty()) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, title.c_str(), subtitle.c_str(), &r.gl);
  const size_t row = static_cast<size_t>(width_) * 3;
  std::vector<uint8_t> bottom_up(row * static_cast<size_t>(height_));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &r.gl);
  rgb.resize(bottom_up.size());
  for (int y = 0; y < height_; ++y)
    std::memcpy(rgb.data() + row * static_cast<size_t>(y),
                bottom_up.data() + row * static_cast<size_t>(height_ - 1 - y), row);
}

std::vector<uint8_t> side_by_side(const std::vector<std::vector<uint8_t>>& frames, int width, int height) {
  const size_t n = frames.size(), row = static_cast<size_t>(width) * 3;
  std::vector<uint8_t> out(n * row * static_cast<size_t>(height));
  for (size_t i = 0; i < n; ++i)
    for (int y = 0; y < height; ++y)
      std::memcpy(out.data() + (static_cast<size_t>(y) * n + i) * row, frames[i].data() + static_cast<size_t>(y) * row,
                  row);
  return out;
}

FrameWriter::FrameWriter(const std::string& path, int width, int height, double fps)
    : path_(path), frame_bytes_(static_cast<size_t>(width) * static_cast<size_t>(height) * 3) {
  if (!std::filesystem::exists("/usr/bin/ffmpeg"))
    throw UserError("render: /usr/bin/ffmpeg is missing (apt install ffmpeg)");
  const std::string ext = std::filesystem::path(path).extension().string();
  std::string options;
  if (ext == ".mp4")
    options = "-pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2'";
  else if (ext == ".png")
    options = "-frames:v 1 -update 1";
  else
    throw UserError("render: '" + path + "' must end in .mp4 (a video) or .png (an image)");
  std::string quoted = "'";
  for (char c : path) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  const std::string command = "/usr/bin/ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
                              std::to_string(width) + "x" + std::to_string(height) + " -r " + std::to_string(fps) +
                              " -i - " + options + " " + quoted;
  std::signal(SIGPIPE, SIG_IGN);  // a failing ffmpeg is an error to report, not a signal that kills us
  pipe_ = popen(command.c_str(), "w");
  if (!pipe_) throw UserError("render: cannot start ffmpeg");
}

void FrameWriter::add(const std::vector<uint8_t>& rgb) {
  if (!pipe_ || rgb.size() != frame_bytes_) {
    failed_ = true;
    return;
  }
  if (std::fwrite(rgb.data(), 1, rgb.size(), static_cast<FILE*>(pipe_)) != rgb.size()) failed_ = true;
}

void FrameWriter::close() {
  if (!pipe_) return;
  const int status = pclose(static_cast<FILE*>(pipe_));
  pipe_ = nullptr;
  if (failed_ || status != 0) throw UserError("render: ffmpeg could not write '" + path_ + "'");
}

FrameWriter::~FrameWriter() {
  if (pipe_) pclose(static_cast<FILE*>(pipe_));
}

}  // namespace lnt
