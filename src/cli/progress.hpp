// A progress bar on stderr: redrawn in place on a terminal, a line every tenth otherwise.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace ctap::cli {

class Progress {
 public:
  Progress(std::string what, int total)
      : what_(std::move(what)),
        total_(total),
        tty_(isatty(STDERR_FILENO)),
        start_(std::chrono::steady_clock::now()) {}
  void update(int done, const std::string& detail) {
    const double elapsed = seconds();
    const double eta = done > 0 ? elapsed / done * (total_ - done) : 0.0;
    const int width = 30, filled = total_ > 0 ? width * done / total_ : width;
    if (tty_) {
      std::fprintf(stderr, "\r%s [%s%s] %d/%d  %5.1fs elapsed, eta %5.1fs  %-40.40s", what_.c_str(),
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                   total_, elapsed, eta, detail.c_str());
      if (done == total_) std::fputc('\n', stderr);
    } else if (done == total_ || done * 10 / std::max(1, total_) != last_tenth_) {
      last_tenth_ = done * 10 / std::max(1, total_);
      std::fprintf(stderr, "%s %d/%d  %.1fs elapsed, eta %.1fs  %s\n", what_.c_str(), done, total_,
                   elapsed, eta, detail.c_str());
    }
    std::fflush(stderr);
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string what_;
  int total_;
  bool tty_;
  int last_tenth_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ctap::cli
