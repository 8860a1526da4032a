// The trainer as a module that `ctap train` loads at run time (dlopen), so that libtorch is
// mapped only into a process that trains: planning, checking and benchmarking start without it.
#include "ctap/rl/train_module.hpp"

#include "ctap/rl/trainer.hpp"

extern "C" void ctap_train_entry(const ctap::rl::TrainConfig* config, const char* out_dir,
                                 int resume, const ctap::rl::TrainProgressFn* progress) {
  ctap::rl::train(*config, out_dir, resume != 0,
                  progress ? *progress : ctap::rl::TrainProgressFn{});
}
