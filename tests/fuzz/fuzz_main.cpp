// One libFuzzer program per target: CTAP_FUZZ_TARGET names a function of targets.hpp.
#include <cstddef>
#include <cstdint>

#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ctap::fuzz::CTAP_FUZZ_TARGET(data, size);
  return 0;
}
