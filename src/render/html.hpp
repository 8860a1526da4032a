// The plan viewer: one self-contained HTML file (three.js from Debian's libjs-three inlined, the
// scene as a JSON block; no server, no network) that animates runs in their scene: obstacles,
// ground anchors, the platform, UAVs and every cable, each cable coloured by its executed tension
// against its rating, per-cable tension plots, play/pause, a time slider, orbit and zoom.
#pragma once

#include <string>
#include <vector>

#include "ctap/model/scenario.hpp"
#include "ctap/sim/result.hpp"

namespace ctap {

struct ViewedRun {
  std::string label;         // e.g. the planner
  const PlanResult* result;  // its executed trajectory (and its plan, when it has one)
};

// The page: every run in the scene, toggleable; `side_html` (e.g. a results table) goes beside
// it. Throws InputError naming what is missing when three.js cannot be read (CTAP_THREE_DIR, else
// the libjs-three folder found at build time).
std::string viewer_html(const Scenario& scenario, const std::vector<ViewedRun>& runs,
                        const std::string& title, const std::string& side_html = "");

// Escapes &, <, >, " for HTML text and attributes.
std::string html_escape(const std::string& text);

}  // namespace ctap
