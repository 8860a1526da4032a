#include "render/render.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <array>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <mujoco/mujoco.h>
#include <zlib.h>

#include "sim/simulator.hpp"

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

void render_frames(const Scenario& scenario, const Trajectory& trajectory,
                   const std::vector<double>& times, const std::string& png_path,
                   const RenderOptions& o) {
  Simulator sim(scenario);
  const mjModel* m = sim.model();
  mjData* d = sim.data();
  EglContext egl;
  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  mjv_defaultScene(&scn);
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjr_defaultContext(&con);
  mjv_makeScene(m, &scn, 2000);
  mjr_makeContext(m, &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  cam.azimuth = o.azimuth;
  cam.elevation = o.elevation;
  cam.distance = o.distance;
  for (int c = 0; c < 3; ++c) cam.lookat[c] = o.lookat[c];
  opt.flags[mjVIS_TENDON] = 1;
  const int W = std::min(o.width, con.offWidth), H = std::min(o.height, con.offHeight);
  const int n = static_cast<int>(times.size());
  std::vector<unsigned char> sheet(3 * W * n * H), frame(3 * W * H);
  for (int f = 0; f < n; ++f) {
    const Configuration q = trajectory.configuration_at(times[f]);
    sim.set_actuators(q.aerial, trajectory.winch_lengths_at(times[f]));
    sim.place_platform(q.platform);
    sim.place_obstacles(times[f]);
    mj_forward(m, d);
    mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
    const mjrRect viewport{0, 0, W, H};
    mjr_render(viewport, &scn, &con);
    char label[64];
    std::snprintf(label, sizeof(label), "t = %.1f s", times[f]);
    mjr_overlay(mjFONT_BIG, mjGRID_TOPLEFT, viewport, label, nullptr, &con);
    mjr_readPixels(frame.data(), nullptr, viewport, &con);
    // rows come bottom-up
    for (int y = 0; y < H; ++y)
      std::memcpy(&sheet[3 * (W * n * y + W * f)], &frame[3 * W * (H - 1 - y)], 3 * W);
  }
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  write_png(png_path, W * n, H, sheet);
}

}  // namespace ctap
