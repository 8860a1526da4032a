// The ctap subcommands. Each returns the process exit status (0 done, 2 bad input, 1 internal).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "ctap/api/options.hpp"
#include "ctap/model/scenario.hpp"

namespace ctap::cli {

// `--planners a,b,c`: the names in order; InputError naming `flag` for an empty list or entry, an
// unknown planner (with the known ones) or one named twice.
std::vector<std::string> planner_list(const std::string& text, const std::string& flag);
// An output file, checked before any planning: InputError naming `flag` and the path when it is
// empty, a folder, or in a folder that does not exist or cannot be written.
void check_output_file(const std::string& path, const std::string& flag);
// An output folder, created before any planning; InputError naming `flag` and the folder when it
// cannot be (a file of that name, no permission, an empty name).
void make_output_folder(const std::string& dir, const std::string& flag);

// The command-line flags of every option (options_of), on `cmd`, for `*options` (which must
// outlive the command; its values are the defaults shown). `skip`: fields left out.
class OptionFlags {
 public:
  OptionFlags(CLI::App* cmd, PlanOptions* options, const std::vector<std::string>& skip = {});
  // Sets the options given on the command line and validates them all; InputError naming the
  // flag for a bad value (PlanOptions::validate's field names are the library's).
  void apply() const;
  // The flag of a field (e.g. "--certificate-screening" for "optimizer.certificate_screening");
  // the field itself when no flag sets it.
  std::string flag_of(const std::string& field) const;
  // The error as the command line names it (its flag for the field).
  InputError named(const OptionError& e) const;

 private:
  struct Given {
    CLI::Option* option = nullptr;
    std::vector<std::string> texts;
    bool flag = false;
  };
  PlanOptions* options_;
  std::vector<Option> table_;
  std::vector<std::shared_ptr<Given>> given_;
};

void add_check(CLI::App& app);
void add_suite(CLI::App& app);
void add_import(CLI::App& app);
void add_plan(CLI::App& app);
void add_bench(CLI::App& app);
void add_train(CLI::App& app);
void add_compare(CLI::App& app);

}  // namespace ctap::cli
