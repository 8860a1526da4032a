// Offscreen pictures of the MuJoCo simulation (EGL, headless) written as PNG, and videos.
#pragma once

#include <string>
#include <vector>

#include "ctap/model/scenario.hpp"
#include "ctap/model/trajectory.hpp"

namespace ctap {

struct RenderOptions {
  int width = 800, height = 600;
  double azimuth = -120.0, elevation = -30.0, distance = 4.5;  // camera [deg, deg, m]
  Vec3 lookat{0.3, -0.4, 0.6};
};

// Frames of a trajectory (the configuration at each given time; the platform where the plan puts
// it), tiled left to right into one PNG. Throws std::runtime_error when no OpenGL context can be
// made (no EGL device).
void render_frames(const Scenario& scenario, const Trajectory& trajectory,
                   const std::vector<double>& times, const std::string& png_path,
                   const RenderOptions& options = {});

// A video of a trajectory (fps frames per simulated second, each with its time stamp) as MP4
// (H.264) through ffmpeg, which must be on PATH: InputError naming it when it is not, or when it
// fails.
void render_video(const Scenario& scenario, const Trajectory& trajectory,
                  const std::string& mp4_path, double fps = 25.0,
                  const RenderOptions& options = {});

// Encode RGB rows (top row first) as a PNG file.
void write_png(const std::string& path, int width, int height,
               const std::vector<unsigned char>& rgb);

}  // namespace ctap
