// Wall time since a point, in seconds (planning times, solve times, progress), and deadlines
// (planners' time limits).
#pragma once

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ctap {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A request to stop all work in this process (Python's KeyboardInterrupt): while it is set, every
// deadline counts as passed, so planners stop as at their time limits.
void request_stop(bool stop);
bool stop_requested();
// Thrown by long work (a bench run) that stopped at a stop request before it was done.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A moment on the steady clock by which work must stop; the default is none (never passes but
// while a stop is requested).
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  Deadline() = default;
  // `seconds` from now; a limit that is not positive and finite means none
  static Deadline after(double seconds) {
    Deadline d;
    if (seconds > 0.0 && std::isfinite(seconds))
      d.at_ = Clock::now() +
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    return d;
  }
  bool set() const { return at_ != Clock::time_point::max() || stop_requested(); }
  bool passed() const { return stop_requested() || (set() && Clock::now() >= at_); }
  // [s] left (0 once passed; infinity when none)
  double remaining_s() const {
    if (stop_requested()) return 0.0;
    if (!set()) return std::numeric_limits<double>::infinity();
    const double left = std::chrono::duration<double>(at_ - Clock::now()).count();
    return left > 0.0 ? left : 0.0;
  }
  // the earlier of the two
  Deadline min(const Deadline& other) const { return other.at_ < at_ ? other : *this; }

 private:
  Clock::time_point at_ = Clock::time_point::max();
};

}  // namespace ctap
