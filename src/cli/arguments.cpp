#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "cli/commands.hpp"
#include "ctap/api/api.hpp"

namespace ctap::cli {

std::vector<std::string> planner_list(const std::string& text, const std::string& flag) {
  const std::vector<std::string> known = planner_names();
  std::string names;
  for (const std::string& n : known) names += (names.empty() ? "" : ", ") + n;
  std::vector<std::string> out;
  std::stringstream list(text);
  for (std::string name; std::getline(list, name, ',');) {
    if (name.empty())
      throw InputError(flag + ": expected comma-separated planners (" + names + "), got '" + text +
                       "'");
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw InputError(flag + ": expected planners among " + names + ", got '" + name + "'");
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw InputError(flag + ": planner '" + name + "' named twice");
    out.push_back(name);
  }
  if (out.empty()) throw InputError(flag + ": expected at least one planner (" + names + ")");
  return out;
}

OptionFlags::OptionFlags(CLI::App* cmd, PlanOptions* options, const std::vector<std::string>& skip)
    : options_(options), table_(options_of(*options)) {
  for (const Option& o : table_) {
    auto g = std::make_shared<Given>();
    given_.push_back(g);
    if (std::find(skip.begin(), skip.end(), o.field) != skip.end()) continue;
    std::string help = o.help;
    if (std::holds_alternative<bool*>(o.value)) {
      g->option = cmd->add_flag(o.flag, g->flag, help);
      continue;
    }
    const std::string now = option_text(o);
    if (!o.choices.empty()) {
      std::string names;
      for (const std::string& c : o.choices) names += (names.empty() ? "" : "|") + c;
      help += " {" + names + "}";
    }
    if (!now.empty()) help += " (default " + now + ")";
    // (texts, not numbers: the library parses and checks them, its messages name the flag)
    g->option = cmd->add_option(o.flag, g->texts, help);
    const char* type = std::holds_alternative<double*>(o.value)                ? "FLOAT"
                       : std::holds_alternative<int*>(o.value)                 ? "INT"
                       : std::holds_alternative<std::uint64_t*>(o.value)       ? "UINT"
                       : std::holds_alternative<IpoptSettings*>(o.value)       ? "NAME=VALUE"
                       : std::holds_alternative<std::vector<double>*>(o.value) ? "FLOAT,..."
                                                                               : "TEXT";
    g->option->type_name(type);
    if (!std::holds_alternative<IpoptSettings*>(o.value)) g->option->expected(1);
  }
}

InputError OptionFlags::named(const OptionError& e) const {
  return InputError(flag_of(e.field()) + ": " + e.message());
}

std::string OptionFlags::flag_of(const std::string& field_name) const {
  // (run_bench names them options.FIELD)
  const std::string field =
      field_name.rfind("options.", 0) == 0 ? field_name.substr(8) : field_name;
  if (field == "planner") return "--planner";
  for (size_t k = 0; k < table_.size(); ++k)
    if (field == table_[k].field && given_[k]->option) return table_[k].flag;
  return field;
}

void OptionFlags::apply() const {
  try {
    for (size_t k = 0; k < table_.size(); ++k) {
      const Option& o = table_[k];
      const Given& g = *given_[k];
      if (!g.option || g.option->count() == 0) continue;
      if (auto* b = std::get_if<bool*>(&o.value)) {
        **b = !o.negated;
      } else {
        for (const std::string& text : g.texts) set_option(o, text);
      }
    }
    options_->validate();
  } catch (const OptionError& e) {
    throw named(e);
  }
}

void check_output_file(const std::string& path, const std::string& flag) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(flag + ": expected a file name, got an empty one");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(flag + " " + path + ": is a folder");
  const fs::path parent =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(parent, ec))
    throw InputError(flag + " " + path + ": no folder " + parent.string());
  // opened as it will be written (an existing file kept as it is; a new one removed again)
  const bool existed = fs::exists(path, ec);
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0)
    throw InputError(flag + " " + path + ": cannot be written (" + std::strerror(errno) + ")");
  close(fd);
  if (!existed) fs::remove(path, ec);
}

void make_output_folder(const std::string& dir, const std::string& flag) {
  if (dir.empty()) throw InputError(flag + ": expected a folder, got an empty name");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(flag + " " + dir + ": cannot create a folder there" +
                     (ec ? " (" + ec.message() + ")" : " (a file of that name exists)"));
}

}  // namespace ctap::cli
