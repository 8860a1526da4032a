// What the study programs of benchmarks/ (ctap_warmstart, ctap_oracle_guess) share: the median of
// their samples, and a main that runs the BLAS on one thread, as the ctap command does, and turns
// an exception into one line on stderr and exit status 2.
#pragma once

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <iostream>
#include <vector>

namespace ctap::study {

// NaN when there are none
inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline int main(const char* program, int (*run)(int, char**), int argc, char** argv) {
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace ctap::study
