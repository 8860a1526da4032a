// The fuzz targets' bodies, one per parser of what ctap reads: shared by the libFuzzer programs
// (tests/fuzz/fuzz_main.cpp, CTAP_FUZZ=ON builds) and the corpus replay test (corpus_test.cpp),
// so that every input a fuzzer ever kept runs in every test run.
//
// The contract: any byte string gives a value or an InputError, never another exception, a
// crash, a hang or an unbounded allocation; and what parses writes back to what parses the same.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ctap::fuzz {

using Target = void (*)(const std::uint8_t* data, std::size_t size);

void scenario(const std::uint8_t* data, std::size_t size);      // a scenario file
void suite(const std::uint8_t* data, std::size_t size);         // a suite file
void train_config(const std::uint8_t* data, std::size_t size);  // ctap train --config
void policy(const std::uint8_t* data, std::size_t size);        // a .ctp policy file
void checkpoint(const std::uint8_t* data, std::size_t size);    // checkpoint/state.json
void coltrans(const std::uint8_t* data, std::size_t size);  // a coltrans-planning problem (YAML)

struct NamedTarget {
  const char* name;
  Target run;
};
// every target, by the name of its corpus folder (tests/fuzz/corpus/NAME)
const std::vector<NamedTarget>& targets();

}  // namespace ctap::fuzz
