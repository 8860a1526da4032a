#include "ctap/model/stopwatch.hpp"

#include <atomic>

namespace ctap {

namespace {
std::atomic<bool> g_stop{false};
}  // namespace

void request_stop(bool stop) {
  g_stop.store(stop, std::memory_order_relaxed);
}

bool stop_requested() {
  return g_stop.load(std::memory_order_relaxed);
}

}  // namespace ctap
