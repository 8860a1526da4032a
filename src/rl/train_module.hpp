// The trainer module's entry point (train_module.cpp, built as libctap_train.so): what `ctap
// train` looks up after dlopen. The arguments are those of rl::train; exceptions (InputError
// among them) pass through.
#pragma once

#include <functional>

#include "ctap/rl/train_config.hpp"

namespace ctap::rl {
struct TrainProgress;
using TrainProgressFn = std::function<void(const TrainProgress&)>;
}  // namespace ctap::rl

inline constexpr const char* kTrainModuleEntry = "ctap_train_entry";
extern "C" {
using CtapTrainEntry = void (*)(const ctap::rl::TrainConfig* config, const char* out_dir,
                                int resume, const ctap::rl::TrainProgressFn* progress);
}
