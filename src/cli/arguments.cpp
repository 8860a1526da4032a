#include <algorithm>
#include <filesystem>
#include <sstream>

#include "api/api.hpp"
#include "cli/commands.hpp"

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

void make_output_folder(const std::string& dir, const std::string& flag) {
  if (dir.empty()) throw InputError(flag + ": expected a folder, got an empty name");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(flag + " " + dir + ": cannot create a folder there" +
                     (ec ? " (" + ec.message() + ")" : " (a file of that name exists)"));
}

}  // namespace ctap::cli
