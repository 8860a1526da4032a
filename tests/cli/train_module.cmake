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
execute_process(COMMAND ${CTAP} train --config ${dir}/config.json --out ${dir}/run --no-install
                        --validate 0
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

# one command for a team: --robot takes a robot object (or a scenario), MAPPO by --algorithm; the
# policy is installed where the learned planners look (CTAP_POLICY_DIR here, not the user's
# home) and judged on the team's validation scenes beside its guide
file(WRITE ${dir}/robot.json "{\"aerial_cable_lengths\": [1, 1, 1], \"ground_anchors\": []}\n")
file(REMOVE_RECURSE ${dir}/installed)
execute_process(COMMAND ${CMAKE_COMMAND} -E env CTAP_POLICY_DIR=${dir}/installed
                        ${CTAP} train --robot ${dir}/robot.json --algorithm mappo --steps 1000
                        --validate 2 --out ${dir}/team
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(GLOB installed ${dir}/installed/3uav-1m-*.ctp)
if(NOT rc EQUAL 0 OR NOT installed OR NOT out MATCHES "installed: .*3uav-1m-"
   OR NOT out MATCHES "\\| marl, the guide alone, heading for the target \\| [0-2]/2 \\|"
   OR NOT EXISTS ${dir}/team/validation.md)
  message(FATAL_ERROR "ctap train --robot failed (${rc}): ${out}\n${err}")
endif()
file(READ ${dir}/team/config.json cfg)
if(NOT cfg MATCHES "\"algorithm\": \"mappo\"" OR NOT cfg MATCHES "\"guided\": true")
  message(FATAL_ERROR "ctap train --robot: not the recipe with MAPPO:\n${cfg}")
endif()
execute_process(COMMAND ${CTAP} train --robot ${dir}/missing.json --out ${dir}/none
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "missing.json")
  message(FATAL_ERROR "ctap train --robot with a missing file: expected exit 2 naming it, got ${rc}: ${err}")
endif()
# a scenario names the team by its "robot"
execute_process(COMMAND ${CTAP} train --robot ${DATA}/team_3_3.json --steps 300 --validate 0
                        --no-install --out ${dir}/from-scenario
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${dir}/from-scenario/config.json cfg)
if(NOT rc EQUAL 0 OR NOT cfg MATCHES "\\[\n *-0.75,\n *-1.3,")
  message(FATAL_ERROR "ctap train --robot SCENARIO: not its team (${rc}): ${err}\n${cfg}")
endif()
