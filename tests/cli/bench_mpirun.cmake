# Shards as processes under mpirun (2 ranks), joined with ctap bench merge.
set(dir ${OUT}/bench-mpi)
file(REMOVE_RECURSE ${dir})
find_program(MPIRUN mpirun REQUIRED)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
execute_process(COMMAND ${MPIRUN} --oversubscribe -n 2 ${CTAP} bench --count 3 --planners ompl
                        --shard mpi --out ${dir}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mpirun ctap bench failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${CTAP} bench merge ${dir}/shard-1 ${dir}/shard-2 --out ${dir}/merged
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ctap bench merge failed (${rc}): ${err}")
endif()
file(READ ${dir}/merged/summary.json summary)
string(JSON count GET "${summary}" count)
string(JSON runs LENGTH "${summary}" runs)
if(NOT count EQUAL 3 OR NOT runs EQUAL 3)
  message(FATAL_ERROR "merged summary: count ${count}, runs ${runs}; expected 3 and 3")
endif()
