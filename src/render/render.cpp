#include "ctap/render/render.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <mujoco/mujoco.h>
#include <zlib.h>

#include "ctap/sim/simulator.hpp"

namespace ctap {

namespace {

std::uint32_t crc32(const unsigned char* data, size_t n, std::uint32_t crc = 0) {
  static std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

void put32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xff);
}

void chunk(std::string& out, const char* type, const std::string& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  std::string body = std::string(type, 4) + data;
  out += body;
  put32(out, crc32(reinterpret_cast<const unsigned char*>(body.data()), body.size()));
}

// a headless OpenGL context through EGL (Mesa's surfaceless platform, else the default display)
struct EglContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EglContext() {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display)
      display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr))
      throw std::runtime_error("EGL: no display for offscreen rendering");
    const EGLint attribs[] = {EGL_RED_SIZE,
                              8,
                              EGL_GREEN_SIZE,
                              8,
                              EGL_BLUE_SIZE,
                              8,
                              EGL_DEPTH_SIZE,
                              24,
                              EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT,
                              EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT,
                              EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(display, attribs, &config, 1, &n) || n < 1)
      throw std::runtime_error("EGL: no suitable configuration");
    eglBindAPI(EGL_OPENGL_API);
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) throw std::runtime_error("EGL: cannot create a context");
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
      throw std::runtime_error("EGL: cannot make the context current");
  }
  ~EglContext() {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    eglTerminate(display);
  }
};

}  // namespace

void write_png(const std::string& path, int width, int height,
               const std::vector<unsigned char>& rgb) {
  std::string raw;
  for (int y = 0; y < height; ++y) {
    raw += '\0';  // filter: none
    raw.append(reinterpret_cast<const char*>(rgb.data() + 3 * width * y), 3 * width);
  }
  uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
  std::string z(zlen, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &zlen,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                Z_BEST_COMPRESSION) != Z_OK)
    throw std::runtime_error("zlib: compression failed");
  z.resize(zlen);
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put32(ihdr, width);
  put32(ihdr, height);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open for writing");
  f.write(png.data(), static_cast<std::streamsize>(png.size()));
}

namespace {

// MuJoCo's offscreen renderer on an EGL context, one trajectory: frames at given times, RGB rows
// top row first, each with its time stamp.
class FrameRenderer {
 public:
  FrameRenderer(const Scenario& scenario, const Trajectory& trajectory, const RenderOptions& o)
      : sim_(scenario), trajectory_(trajectory) {
    mjv_defaultScene(&scn_);
    mjv_defaultCamera(&cam_);
    mjv_defaultOption(&opt_);
    mjr_defaultContext(&con_);
    mjv_makeScene(sim_.model(), &scn_, 2000);
    mjr_makeContext(sim_.model(), &con_, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    cam_.azimuth = o.azimuth;
    cam_.elevation = o.elevation;
    cam_.distance = o.distance;
    for (int c = 0; c < 3; ++c) cam_.lookat[c] = o.lookat[c];
    opt_.flags[mjVIS_TENDON] = 1;
    // even sizes: what video encoders (4:2:0) take
    width_ = std::min(o.width, con_.offWidth) & ~1;
    height_ = std::min(o.height, con_.offHeight) & ~1;
    bottom_up_.resize(3 * width_ * height_);
  }
  ~FrameRenderer() {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
  }
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;
  int width() const { return width_; }
  int height() const { return height_; }

  // the frame at `time` into rgb (3 x width x height, top row first)
  void render(double time, unsigned char* rgb) {
    const Configuration q = trajectory_.configuration_at(time);
    sim_.set_actuators(q.aerial, trajectory_.winch_lengths_at(time));
    sim_.place_platform(q.platform);
    sim_.place_obstacles(time);
    mj_forward(sim_.model(), sim_.data());
    mjv_updateScene(sim_.model(), sim_.data(), &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
    const mjrRect viewport{0, 0, width_, height_};
    mjr_render(viewport, &scn_, &con_);
    char label[64];
    std::snprintf(label, sizeof(label), "t = %.1f s", time);
    mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, viewport, label, nullptr, &con_);
    mjr_readPixels(bottom_up_.data(), nullptr, viewport, &con_);
    for (int y = 0; y < height_; ++y)  // rows come bottom-up
      std::memcpy(rgb + 3 * width_ * y, &bottom_up_[3 * width_ * (height_ - 1 - y)], 3 * width_);
  }

 private:
  EglContext egl_;  // first made, last destroyed
  Simulator sim_;
  const Trajectory& trajectory_;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption opt_;
  mjrContext con_;
  int width_ = 0, height_ = 0;
  std::vector<unsigned char> bottom_up_;
};

// the path of `program` on PATH, or ""
std::string find_program(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

}  // namespace

void render_frames(const Scenario& scenario, const Trajectory& trajectory,
                   const std::vector<double>& times, const std::string& png_path,
                   const RenderOptions& o) {
  FrameRenderer r(scenario, trajectory, o);
  const int W = r.width(), H = r.height(), n = static_cast<int>(times.size());
  std::vector<unsigned char> sheet(3 * W * n * H), frame(3 * W * H);
  for (int f = 0; f < n; ++f) {
    r.render(times[f], frame.data());
    for (int y = 0; y < H; ++y)
      std::memcpy(&sheet[3 * (W * n * y + W * f)], &frame[3 * W * y], 3 * W);
  }
  write_png(png_path, W * n, H, sheet);
}

void render_video(const Scenario& scenario, const Trajectory& trajectory,
                  const std::string& mp4_path, double fps, const RenderOptions& o) {
  if (trajectory.empty()) throw InputError(mp4_path + ": nothing was executed to film");
  if (!(fps > 0 && fps <= 240)) throw InputError("--video-fps: expected 0 < fps <= 240");
  const std::string ffmpeg = find_program("ffmpeg");
  if (ffmpeg.empty())
    throw InputError(mp4_path +
                     ": writing a video needs ffmpeg, which is not on PATH "
                     "(Debian: sudo apt-get install ffmpeg)");
  FrameRenderer r(scenario, trajectory, o);
  const std::string size = std::to_string(r.width()) + "x" + std::to_string(r.height());
  const std::string rate = std::to_string(fps);
  // ffmpeg reads raw RGB frames on its standard input (no shell: the path is an argument)
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("video: cannot make a pipe");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("video: cannot start ffmpeg");
  if (pid == 0) {
    dup2(fd[0], STDIN_FILENO);
    close(fd[0]);
    close(fd[1]);
    const char* argv[] = {ffmpeg.c_str(), "-y",         "-loglevel",
                          "error",        "-f",         "rawvideo",
                          "-pix_fmt",     "rgb24",      "-s",
                          size.c_str(),   "-r",         rate.c_str(),
                          "-i",           "-",          "-c:v",
                          "libx264",      "-pix_fmt",   "yuv420p",
                          "-movflags",    "+faststart", mp4_path.c_str(),
                          nullptr};
    execv(ffmpeg.c_str(), const_cast<char* const*>(argv));
    _exit(127);
  }
  close(fd[0]);
  // an ffmpeg that stops reading is an error reported below, not a SIGPIPE that ends ctap
  struct sigaction ignore {
  }, before{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &before);
  std::vector<unsigned char> frame(3 * r.width() * r.height());
  bool written = true;
  const double end = trajectory.t.back();
  const int frames = static_cast<int>(std::floor((end - trajectory.t.front()) * fps)) + 1;
  for (int k = 0; k < frames && written; ++k) {
    r.render(trajectory.t.front() + k / fps, frame.data());
    for (size_t off = 0; off < frame.size() && written;) {
      const ssize_t w = write(fd[1], frame.data() + off, frame.size() - off);
      written = w > 0;
      off += w > 0 ? static_cast<size_t>(w) : 0;
    }
  }
  close(fd[1]);
  sigaction(SIGPIPE, &before, nullptr);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!written || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(mp4_path + ": ffmpeg failed (exit status " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

}  // namespace ctap
