# Bad command-line values: exit status 2 and one line on stderr naming the flag and what was
# expected, before any planning.
include(${CMAKE_CURRENT_LIST_DIR}/expect_bad.cmake)

file(WRITE ${OUT}/bad-flags-a-file "")
expect_bad("--out ${OUT}/bad-flags-a-file: cannot create a folder there"
           compare --out ${OUT}/bad-flags-a-file)
expect_bad("--out /proc/ctap-x: cannot create a folder there" compare --out /proc/ctap-x)
expect_bad("--planners: expected planners among" compare --planners opt,foo --out ${OUT}/bad-flags)
expect_bad("got 'foo'" bench --planners foo --count 1 --out ${OUT}/bad-flags)
# (an empty argument, written out: a function's ARGN drops it)
execute_process(COMMAND ${CTAP} compare --planners "" --out ${OUT}/bad-flags RESULT_VARIABLE rc
                ERROR_VARIABLE err)
string(FIND "${err}" "--planners: expected at least one planner" at)
if(NOT rc EQUAL 2 OR at EQUAL -1)
  message(FATAL_ERROR "ctap compare --planners '': exit status ${rc}, stderr: ${err}")
endif()
expect_bad("--planners: expected comma-separated planners" bench --planners opt,,ompl --count 1
           --out ${OUT}/bad-flags)
expect_bad("--planners: planner 'opt' named twice" bench --planners opt,opt --count 2
           --out ${OUT}/bad-flags)
expect_bad("suite: expected paper, realworld" bench --suite paperr --count 1 --out ${OUT}/bad-flags)
expect_bad("got 'clutter'" bench --suite clutter --count 1 --out ${OUT}/bad-flags)

# option values, in the flags' names, with what was expected (the library's checks)
expect_bad("--time-limit: expected seconds >= 0 (0: none), got -1" plan --time-limit -1)
expect_bad("--ompl-time: expected seconds > 0, got 0" plan --ompl-time 0)
expect_bad("--seed: expected an integer in [0, 18446744073709551615], got '-1'" plan --seed -1)
expect_bad("--seed: expected an integer" bench --seed 18446744073709551616 --out ${OUT}/bad-flags)
expect_bad("--certificate-screening: expected a distance >= 0 m" compare --certificate-screening -1
           --out ${OUT}/bad-flags)
expect_bad("--linear-solver: expected one of ldl, mumps, got 'ma27'" plan --linear-solver ma27)
expect_bad("--ipopt: expected NAME=VALUE" plan --ipopt mu_init)
expect_bad("--failed-actuator: expected -1 (none) or an actuator 0..3 of this team, got 9"
           plan --failed-actuator 9)
expect_bad("--aerial-length-scale: expected one factor per UAV of this team (2), got 1"
           plan --aerial-length-scale 1.1)
expect_bad("--aerial-length-scale: expected numbers separated by commas, got '1.1,x'"
           plan --aerial-length-scale 1.1,x)
expect_bad("--payload-mass-scale: expected a factor in (0, 10], got 0" plan --payload-mass-scale 0)
expect_bad("--replan-period: expected seconds in (0, 60]" bench --replan-period 0
           --out ${OUT}/bad-flags)
expect_bad("--replan-timing: expected one of fixed, wall, paused, got 'live'" plan
           --replan-timing live)
expect_bad("--cycle-budget: expected seconds in (0, 60], got 0" plan --cycle-budget 0)
# outputs that cannot be written, found before planning
expect_bad("--out /nonexistent-ctap/r.json: no folder /nonexistent-ctap" plan
           --out /nonexistent-ctap/r.json)
expect_bad("--svg /proc/ctap-x.svg: cannot be written" plan --svg /proc/ctap-x.svg)
expect_bad("--html ${OUT}: is a folder" plan --html ${OUT})
execute_process(COMMAND ${CTAP} plan --out "" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
string(FIND "${err}" "--out: expected a file name, got an empty one" at)
if(NOT rc EQUAL 2 OR at EQUAL -1 OR NOT out STREQUAL "")
  message(FATAL_ERROR "ctap plan --out '': exit status ${rc}, stderr: ${err}")
endif()
# a suite file where one scenario is expected
execute_process(COMMAND ${CTAP} suite --count 1 --out ${OUT}/bad-flags-suite.json OUTPUT_QUIET)
expect_bad("scenarios: expected one scenario, got a suite file" plan ${OUT}/bad-flags-suite.json)
