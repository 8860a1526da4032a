// Every input of the fuzz corpus (seeds, and what fuzzing kept or found: tests/fuzz/README.md)
// through its target, in every test run: a crash found once stays fixed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz/targets.hpp"

namespace ctap::fuzz {
namespace {

namespace fs = std::filesystem;

TEST(FuzzCorpus, EveryInputParsesOrIsBadInput) {
  const fs::path root = fs::path(CTAP_SOURCE_DIR) / "tests" / "fuzz";
  int inputs = 0;
  for (const NamedTarget& t : targets()) {
    int of_target = 0;
    for (const char* folder : {"corpus", "regressions"}) {
      const fs::path dir = root / folder / t.name;
      if (!fs::is_directory(dir)) continue;
      for (const auto& entry : fs::directory_iterator(dir)) {
        std::ifstream f(entry.path(), std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(f)), {});
        SCOPED_TRACE(entry.path().string());
        t.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        ++of_target;
      }
    }
    EXPECT_GT(of_target, 0) << "no corpus for " << t.name;
    inputs += of_target;
  }
  RecordProperty("inputs", inputs);
}

}  // namespace
}  // namespace ctap::fuzz
