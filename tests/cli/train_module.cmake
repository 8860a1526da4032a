# ctap train through its module: libtorch is loaded by `ctap train` alone (the executable does not
# depend on it), a short run writes its policy, and an error inside the module is bad input.
execute_process(COMMAND ldd ${CTAP} OUTPUT_VARIABLE deps RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ldd ${CTAP} failed (${rc})")
endif()
if(deps MATCHES "libtorch|libc10")
  message(FATAL_ERROR "ctap depends on libtorch at start-up:\n${deps}")
endif()
set(dir ${OUT}/train-module)
file(REMOVE_RECURSE ${dir})
file(MAKE_DIRECTORY ${dir})
file(WRITE ${dir}/config.json "{\"total_steps\": 200}\n")
execute_process(COMMAND ${CTAP} train --config ${dir}/config.json --out ${dir}/run
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${dir}/run/policy.ctp)
  message(FATAL_ERROR "ctap train failed (${rc}): ${err}")
endif()
file(MAKE_DIRECTORY ${dir}/empty)
execute_process(COMMAND ${CTAP} train --resume ${dir}/empty --config ${dir}/config.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no checkpoint to resume from")
  message(FATAL_ERROR "resume without a checkpoint: expected exit 2 with the reason, got ${rc}: ${err}")
endif()
