# Every bad scenario: exit status 2 and one line on stderr that names the key.
include(${CMAKE_CURRENT_LIST_DIR}/expect_bad.cmake)
set(cases
  "malformed.json|malformed JSON at line 2"
  "unknown_key.json|targit: unknown key"
  "wrong_type.json|start: expected 3 finite numbers"
  "nan.json|got [NaN,-1.096,0.853]"
  "infinite.json|robot.platform_mass: expected a positive number"
  "negative_size.json|obstacles[0].size: expected 3 non-negative numbers"
  "start_inside.json|start: expected a point outside every obstacle"
  "target_inside.json|target: expected a point outside every obstacle"
  "target_outside.json|target: expected a point inside the workspace"
  "anchor_inside.json|robot.ground_anchors[0]: expected an anchor outside every obstacle"
  "aerial_count.json|start_aerial: expected 2 UAV positions"
  "cable_type.json|robot.aerial_cable_lengths[1]: expected a positive number"
  "start_ratings.json|robot.tension_max_aerial: the start needs"
  "start_pretension.json|robot.tension_max_ground: the start needs 10.3 N on cable ground0"
  "deep_nesting.json|malformed JSON at line 1: nested deeper than 64 levels"
  "too_many_obstacles.json|obstacles: expected a list of obstacles, at most 1000 of them, got 1001"
  "one_cable.json|ground_anchors: expected at least two cables in all"
  "duplicate_key.json|duplicate_key.json: robot: expected once, given twice"
  "duplicate_nested_key.json|obstacles[0].size: expected once, given twice"
  "coltrans_numofcables.yaml|cables.lengths: expected 3 numbers (one length per cable, numofcables = 3)"
  "coltrans_missing_key.yaml|payload.goal: missing key"
  "coltrans_cylinder.yaml|environment.obstacles[0].type: expected box"
  "coltrans_angles.yaml|payload.start: expected 11 numbers"
  "coltrans_deep.yaml|line 2: nested deeper than 64 levels"
  "coltrans_unclosed.yaml|line 16: a"
  "coltrans_unclosed.yaml|that is never closed"
  "coltrans_anchor.yaml|line 5: unsupported YAML feature '&'"
)
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 file)
  list(GET parts 1 expected)
  expect_bad("${expected}" check ${DATA}/bad/${file})
  set(err "${bad_stderr}")
  string(FIND "${err}" "${file}" named)
  if(named EQUAL -1)
    message(FATAL_ERROR "${file}: stderr does not name the file:\n${err}")
  endif()
  message(STATUS "${file}: ${err}")
endforeach()
# ctap plan rejects them the same way, before any planning
foreach(file start_ratings.json start_pretension.json)
  expect_bad("${file}" plan ${DATA}/bad/${file} --planner opt)
endforeach()
execute_process(COMMAND ${CTAP} check ${DATA}/does-not-exist.json RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "missing file: exit status ${rc}, expected 2")
endif()
# a scenario whose start no planner can use: `check` reports it, then exits 2 naming the start
execute_process(COMMAND ${CTAP} check ${DATA}/infeasible_start.json RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${err}" "infeasible_start.json: start: infeasible: ground cable 0 within its radius" at)
string(FIND "${out}" "start  [0.000, 0.000, 0.500]: infeasible" report)
if(NOT rc EQUAL 2 OR at EQUAL -1 OR report EQUAL -1)
  message(FATAL_ERROR "ctap check infeasible_start.json: exit ${rc}\n${out}\n${err}")
endif()
# a target no configuration can use (a low slab over it): check reports why, then exits 2
execute_process(COMMAND ${CTAP} check ${DATA}/no_placement_at_target.json RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${out}" "infeasible (the UAVs' cables, each at its rating" at)
string(FIND "${err}" "no_placement_at_target.json: target: infeasible: the UAVs' cables" line)
if(NOT rc EQUAL 2 OR at EQUAL -1 OR line EQUAL -1)
  message(FATAL_ERROR "ctap check no_placement_at_target.json: exit ${rc}\n${out}\n${err}")
endif()
