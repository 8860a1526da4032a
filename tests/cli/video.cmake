# ctap plan --video: an MP4 of the execution (ffprobe: frames at the asked rate over the run),
# and without ffmpeg on PATH one line naming it, exit 2.
set(mp4 ${OUT}/plan-video.mp4)
file(REMOVE ${mp4})
execute_process(COMMAND ${CTAP} plan --planner opt --video ${mp4} --video-fps 2 --out ${OUT}/plan-video.json
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "plan --video: exit status ${rc}\n${err}")
endif()
execute_process(COMMAND ffprobe -v error -select_streams v:0 -count_frames
                        -show_entries stream=nb_read_frames,width,height -of csv=p=0 ${mp4}
                OUTPUT_VARIABLE probe RESULT_VARIABLE rc)
string(STRIP "${probe}" probe)
if(NOT rc EQUAL 0 OR NOT probe MATCHES "^800,600,([0-9]+)$")
  message(FATAL_ERROR "ffprobe: ${probe}")
endif()
set(frames ${CMAKE_MATCH_1})
# the executed run's duration from the result: floor(2 * T) + 1 frames
file(READ ${OUT}/plan-video.json result)
string(JSON samples LENGTH "${result}" trajectory t)
math(EXPR last "${samples} - 1")
string(JSON t0 GET "${result}" trajectory t 0)
string(JSON t1 GET "${result}" trajectory t ${last})
# (CMake's math is integer: the duration in tenths of a second, the run starting at 0)
if(NOT t0 EQUAL 0 OR NOT t1 MATCHES "^([0-9]+)(\\.([0-9]))?")
  message(FATAL_ERROR "unexpected times ${t0} .. ${t1}")
endif()
set(tenth "${CMAKE_MATCH_3}")
if(tenth STREQUAL "")
  set(tenth 0)
endif()
math(EXPR expected "(2 * (${CMAKE_MATCH_1} * 10 + ${tenth})) / 10 + 1")
math(EXPR low "${expected} - 1")
math(EXPR high "${expected} + 1")
if(frames LESS low OR frames GREATER high)
  message(FATAL_ERROR "${frames} frames for a run of ${t1} s at 2 per second (${expected} expected)")
endif()
message(STATUS "video: ${probe} (800 x 600, ${frames} frames; run ${t0}-${t1} s)")
# no ffmpeg: a clear line, exit 2
execute_process(COMMAND ${CMAKE_COMMAND} -E env PATH=/nonexistent ${CTAP} plan --planner ompl
                        --video ${OUT}/none.mp4
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
string(STRIP "${err}" err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "needs ffmpeg" OR err MATCHES "\n")
  message(FATAL_ERROR "without ffmpeg: exit ${rc}, stderr:\n${err}")
endif()
