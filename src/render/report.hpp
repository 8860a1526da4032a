// The benchmark report: one self-contained HTML page from a bench summary (summary.json of
// ctap bench): per planner success and failure kinds, planning-time (log scale) and path-ratio
// distributions as inline SVG box plots, and the per-run table, sortable by any column, each run
// linking to its viewer page when one was written.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace ctap {

// `viewer_of(index, planner)`: the relative link of that run's viewer page, or "" for none.
std::string bench_report_html(
    const nlohmann::json& summary,
    const std::function<std::string(int, const std::string&)>& viewer_of = {});

}  // namespace ctap
