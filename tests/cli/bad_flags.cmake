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
