// ctap: plan the motion of cable-towed aerial platforms.
#include <dlfcn.h>

#include <iostream>

#include "cli/commands.hpp"
#include "ctap/model/scenario.hpp"

// Small dense problems on two cores: BLAS threads only contend (with each other and with torch).
void single_threaded_blas() {
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

int main(int argc, char** argv) {
  single_threaded_blas();
  CLI::App app{"ctap: motion planning for cable-towed aerial platforms"};
  app.set_version_flag("--version", "ctap " CTAP_VERSION);
  app.require_subcommand(1);
  ctap::cli::add_check(app);
  ctap::cli::add_suite(app);
  ctap::cli::add_import(app);
  ctap::cli::add_plan(app);
  ctap::cli::add_bench(app);
  ctap::cli::add_train(app);
  ctap::cli::add_compare(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const ctap::InputError& e) {
    std::cerr << "ctap: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ctap: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
