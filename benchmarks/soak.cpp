// The soak (issue 20): COUNT plans in one process, planners and scenario sources mixed, resident
// memory sampled after each plan; then every case again, each in a fresh process (this program
// with --case K), and the results compared. Prints the figures; writes OUT/memory.csv (plan,
// resident MB after malloc_trim, heap in use MB) and OUT/results.jsonl (one result digest per
// case).
//
//   build/benchmarks/ctap_soak --count 2000 --out out/soak
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "cli/progress.hpp"
#include "ctap/api/api.hpp"
#include "ctap/api/bench.hpp"
#include "ctap/model/random.hpp"

namespace ctap {
namespace {

const std::vector<std::string> kPlanners{"opt", "ompl", "hybrid", "marl", "opt-ompl"};

// Case k: from the paper generator, from wider ranges (larger boxes, farther out), or a cluttered
// scene of 8, 16 or 24 boxes, each from its own seeded stream.
Scenario soak_case(std::uint64_t seed, int k) {
  Rng rng(Rng::derive(seed, k));
  CaseRanges wide;
  wide.name = "wide";
  wide.size_lo = {0.1, 0.1, 0.2};
  wide.size_hi = {0.8, 0.8, 1.4};
  wide.center_radius = 1.2;
  for (;;) {
    std::optional<Scenario> s;
    switch (k % 3) {
      case 0:
        s = random_case(rng, k, CaseRanges{});
        break;
      case 1:
        s = random_case(rng, k, wide);
        break;
      default:
        s = clutter_case(rng, k, 8 * (1 + (k / 3) % 3));
    }
    if (s) return *s;
  }
}

std::string planner_of(int k) {
  return kPlanners[(k / 3) % kPlanners.size()];  // every planner meets every source
}

// What must repeat: the judged outcome, to the bit.
std::string digest(int k, const PlanResult& r) {
  double worst = 0.0;
  for (const CableReport& c : r.cables) worst = std::max(worst, c.max_n / c.rating_n);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"case\": %d, \"scenario\": \"%s\", \"planner\": \"%s\", \"status\": \"%s\", "
                "\"iterations\": %d, \"path_length_m\": %.17g, \"final_error_m\": %.17g, "
                "\"min_clearance_m\": %.17g, \"max_tension_ratio\": %.17g}",
                k, r.scenario_name.c_str(), r.planner.c_str(), to_string(r.status), r.iterations,
                r.path_length_m, r.final_error_m, r.min_clearance_m, worst);
  return buf;
}

std::string run_case(std::uint64_t seed, int k) {
  PlanOptions o;
  o.planner = planner_of(k);
  o.seed = seed;
  o.time_limit_s = kBenchTimeLimit;
  return digest(k, solve(soak_case(seed, k), o));
}

struct Memory {
  double resident_mb, heap_mb;
};
// After malloc_trim: memory freed is given back, so what stays resident is what is still held.
Memory memory_now() {
  malloc_trim(0);
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  const struct mallinfo2 m = mallinfo2();
  // in use: small blocks of every arena, and the large ones malloc maps on their own
  return {resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1048576.0,
          static_cast<double>(m.uordblks + m.hblkhd) / 1048576.0};
}

}  // namespace
}  // namespace ctap

int main(int argc, char** argv) {
  using namespace ctap;
  CLI::App app{"ctap soak: many plans in one process; memory and reproducibility"};
  int count = 2000, warmup = 200, only = -1;
  std::uint64_t seed = 1;
  std::string out = "out/soak";
  bool skip_fresh = false;
  app.add_option("--count", count, "Plans (default 2000)")->check(CLI::Range(1, 100000));
  app.add_option("--warmup", warmup, "Plans before memory is the baseline (default 200)");
  app.add_option("--seed", seed, "Seed of the cases and the planners (default 1)");
  app.add_option("--out", out, "Output folder (default out/soak)");
  app.add_option("--case", only, "Run case K alone and print its digest (the fresh-process run)");
  app.add_flag("--no-fresh", skip_fresh, "Skip re-running every case in a fresh process");
  CLI11_PARSE(app, argc, argv);
  try {
    if (only >= 0) {
      std::cout << run_case(seed, only) << "\n";
      return 0;
    }
    std::filesystem::create_directories(out);
    std::ofstream mem(out + "/memory.csv");
    mem << "plan,planner,resident_mb,heap_mb\n";
    std::vector<std::string> digests(count);
    Memory base{0, 0}, peak{0, 0}, last{0, 0};
    {
      cli::Progress bar("soak", count);
      for (int k = 0; k < count; ++k) {
        digests[k] = run_case(seed, k);
        last = memory_now();
        mem << k + 1 << "," << planner_of(k) << "," << last.resident_mb << "," << last.heap_mb
            << "\n";
        if (k + 1 == std::min(warmup, count)) base = last;
        if (k + 1 > warmup) {
          peak.resident_mb = std::max(peak.resident_mb, last.resident_mb);
          peak.heap_mb = std::max(peak.heap_mb, last.heap_mb);
        }
        bar.update(k + 1, digests[k].substr(0, 40));
      }
    }
    {
      std::ofstream res(out + "/results.jsonl");
      for (const std::string& d : digests) res << d << "\n";
    }
    std::printf(
        "plans %d (warm-up %d); resident %.1f MB after warm-up, %.1f MB at the end "
        "(growth %+.1f MB, peak %.1f MB); heap in use %.1f -> %.1f MB (%+.1f MB)\n",
        count, warmup, base.resident_mb, last.resident_mb, last.resident_mb - base.resident_mb,
        peak.resident_mb, base.heap_mb, last.heap_mb, last.heap_mb - base.heap_mb);
    if (skip_fresh) return 0;
    // every case again in a fresh process, two at a time
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    std::atomic<int> next{0}, differ{0}, failed{0};
    std::mutex lock;
    std::ofstream diff(out + "/fresh_differences.txt");
    cli::Progress bar("fresh processes", count);
    int done = 0;
    auto work = [&] {
      for (int k = next++; k < count; k = next++) {
        const std::string cmd =
            self + " --case " + std::to_string(k) + " --seed " + std::to_string(seed);
        std::string got;
        if (FILE* p = popen(cmd.c_str(), "r")) {
          char buf[1024];
          while (std::fgets(buf, sizeof buf, p)) got += buf;
          if (pclose(p) != 0) ++failed;
        } else {
          ++failed;
        }
        if (!got.empty() && got.back() == '\n') got.pop_back();
        const std::lock_guard<std::mutex> g(lock);
        if (got != digests[k]) {
          ++differ;
          diff << "in process: " << digests[k] << "\nfresh:      " << got << "\n";
        }
        bar.update(++done, std::to_string(differ) + " differ");
      }
    };
    std::thread other(work);
    work();
    other.join();
    std::printf(
        "fresh processes: %d of %d results identical to the soak's (%d differ, %d failed "
        "to run)\n",
        count - differ.load(), count, differ.load(), failed.load());
    return differ || failed ? 1 : 0;
  } catch (const InputError& e) {
    std::cerr << "ctap_soak: " << e.what() << "\n";
    return 2;
  }
}
