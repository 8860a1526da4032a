// Wall time since a point, in seconds (planning times, solve times, progress).
#pragma once

#include <chrono>

namespace ctap {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace ctap
