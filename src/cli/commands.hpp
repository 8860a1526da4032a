// The ctap subcommands. Each returns the process exit status (0 done, 2 bad input, 1 internal).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace ctap::cli {

void add_check(CLI::App& app);
void add_suite(CLI::App& app);
void add_plan(CLI::App& app);
void add_bench(CLI::App& app);
void add_train(CLI::App& app);
void add_compare(CLI::App& app);

}  // namespace ctap::cli
