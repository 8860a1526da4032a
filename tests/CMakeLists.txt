include(GoogleTest)
add_executable(ctap_tests
  model/geometry_test.cpp
  model/statics_test.cpp
  model/lower_bound_test.cpp
  model/scenario_test.cpp
  model/coltrans_test.cpp
  model/trajectory_test.cpp
  render/html_test.cpp
  sim/simulator_test.cpp
  optim/derivatives_test.cpp
  optim/optimizer_test.cpp
  optim/kkt_solver_test.cpp
  optim/redundancy_test.cpp
  optim/screening_test.cpp
  sampling/sampler_test.cpp
  sampling/corridor_test.cpp
  api/planners_test.cpp
  api/bench_test.cpp
  api/time_limit_test.cpp
  api/options_test.cpp
  api/realtime_test.cpp
  api/oracle_test.cpp
  rl/env_test.cpp
  rl/guide_test.cpp
  rl/policy_test.cpp
  rl/handover_test.cpp
  rl/trainer_test.cpp
  fuzz/corpus_test.cpp
  fuzz/targets.cpp
)
target_link_libraries(ctap_tests PRIVATE ctap_blas_first ctap::ctap ctap::render ctap::rl ctap::rl_trainer fcl nlohmann_json::nlohmann_json GTest::gtest_main ctap_warnings)
target_compile_definitions(ctap_tests PRIVATE CTAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(ctap_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(ctap_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT CTAP_POLICY_DIR=${CMAKE_CURRENT_BINARY_DIR}/user-policies)

# the command line, end to end (exit codes and messages)
add_test(NAME cli.check_realworld COMMAND ctap check)
add_test(NAME cli.version COMMAND ctap --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^ctap ${PROJECT_VERSION}\n$")
# the defaults run without arguments: plan (auto, the default planner) and compare
add_test(NAME cli.plan_default COMMAND ctap plan --out ${CMAKE_CURRENT_BINARY_DIR}/plan-default.json)
set_tests_properties(cli.plan_default PROPERTIES PASS_REGULAR_EXPRESSION "planner auto on realworld: SUCCESS")
add_test(NAME cli.compare_default COMMAND ctap compare --out ${CMAKE_CURRENT_BINARY_DIR}/compare-out)
set_tests_properties(cli.compare_default PROPERTIES PASS_REGULAR_EXPRESSION "paths.svg")
add_test(NAME cli.bad_input COMMAND ${CMAKE_COMMAND} -DCTAP=$<TARGET_FILE:ctap>
         -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.cmake)
add_test(NAME cli.bad_flags COMMAND ${CMAKE_COMMAND} -DCTAP=$<TARGET_FILE:ctap>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_flags.cmake)
add_test(NAME cli.paper_suite_checks COMMAND ${CMAKE_COMMAND} -DCTAP=$<TARGET_FILE:ctap>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR} -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/suite_check.cmake)
add_test(NAME cli.bench_ompl_log COMMAND ${CMAKE_COMMAND} -DCTAP=$<TARGET_FILE:ctap>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_outputs.cmake)
add_test(NAME cli.bench_mpirun_shards COMMAND ${CMAKE_COMMAND} -DCTAP=$<TARGET_FILE:ctap>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_mpirun.cmake)
add_test(NAME cli.bench_resume_after_kill
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_resume.sh $<TARGET_FILE:ctap>
                 ${CMAKE_CURRENT_BINARY_DIR}/bench-resume)
add_test(NAME cli.train_module COMMAND ${CMAKE_COMMAND} -DCTAP=$<TARGET_FILE:ctap>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR} -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/train_module.cmake)

# ctap used from another CMake project (examples/library), built from scratch and run
add_test(NAME example.library_from_another_project
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/examples/library
                 ${CMAKE_CURRENT_BINARY_DIR}/example-library --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_BUILD_TYPE=Release -DCTAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 --test-command plan_realworld)
set_tests_properties(example.library_from_another_project PROPERTIES
                     ENVIRONMENT CMAKE_BUILD_PARALLEL_LEVEL=2 TIMEOUT 1200
                     PASS_REGULAR_EXPRESSION "success 1, status reached")
# the install tree as another project uses it (find_package and pkg-config)
if(BUILD_SHARED_LIBS)
  add_test(NAME example.install_find_package_and_pkg_config
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   "${Python3_EXECUTABLE}")
  set_tests_properties(example.install_find_package_and_pkg_config PROPERTIES TIMEOUT 600)
endif()
# the Python module (pytest) and its example, from the build tree
find_package(Python3 COMPONENTS Interpreter REQUIRED)
if(CTAP_PYTHON)
  add_test(NAME python.pytest COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                      ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python.example_plan_realworld
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/plan_realworld.py
                   --out ${CMAKE_CURRENT_BINARY_DIR}/python-realworld.png)
  set_tests_properties(python.pytest python.example_plan_realworld PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CTAP_EXE=$<TARGET_FILE:ctap>"
                       TIMEOUT 600)
  set_tests_properties(python.example_plan_realworld PROPERTIES PASS_REGULAR_EXPRESSION "reached")
endif()
# the HTML viewer in headless Chromium: animated, no console error, a canvas that is not blank
find_program(CTAP_CHROMIUM chromium)
add_test(NAME cli.viewer_in_a_browser
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/viewer_check.py $<TARGET_FILE:ctap>
                 ${CMAKE_CURRENT_BINARY_DIR}/viewer-check "${CTAP_CHROMIUM}")
set_tests_properties(cli.viewer_in_a_browser PROPERTIES TIMEOUT 300)
# scripts/policy_guide.py: headers rewritten load and take effect
add_test(NAME cli.policy_guide
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/policy_guide_check.py
                 $<TARGET_FILE:ctap> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/policy-guide)
# no file sends a reader outside the repository for what ctap does
add_test(NAME docs.no_outside_references
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/no_outside_references.cmake)
# the worked example of docs/scenario.md, extracted from the page, passes ctap check
add_test(NAME docs.scenario_example
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/doc_example.py
                 $<TARGET_FILE:ctap> ${PROJECT_SOURCE_DIR}/docs/scenario.md)
# ctap plan --video (MuJoCo frames through ffmpeg), and the message without ffmpeg
add_test(NAME cli.plan_video COMMAND ${CMAKE_COMMAND} -DCTAP=$<TARGET_FILE:ctap>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/video.cmake)
# a scenario with no solution: a status, exit 0, no crash
# (a target under a low ceiling: its placements exist, no way reaches them)
add_test(NAME cli.plan_no_solution COMMAND ctap plan ${CMAKE_CURRENT_SOURCE_DIR}/data/low_ceiling.json --planner opt)
set_tests_properties(cli.plan_no_solution PROPERTIES PASS_REGULAR_EXPRESSION "FAILURE \\((infeasible|solver_failed)\\)")

# no test reads or writes the user's own trained policies (~/.local/share/ctap/policies)
get_property(ctap_cli_tests DIRECTORY PROPERTY TESTS)
foreach(t ${ctap_cli_tests})
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT
               CTAP_POLICY_DIR=${CMAKE_CURRENT_BINARY_DIR}/user-policies)
endforeach()
