find_package(CLI11 REQUIRED)
# ctap_api: the library entry point (planner by name, solve), usable from other projects
add_library(ctap_api api.cpp bench.cpp replan.cpp)
add_library(ctap::ctap ALIAS ctap_api)
target_link_libraries(ctap_api PUBLIC ctap::model ctap::optim ctap::sampling ctap::rl PRIVATE ctap_warnings)
target_compile_definitions(ctap_api PRIVATE CTAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(ctap main.cpp check.cpp plan.cpp bench_cmd.cpp train_cmd.cpp compare.cpp)
set_target_properties(ctap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(ctap PRIVATE ctap_blas_first ctap::ctap CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} ctap_warnings)
# `ctap train` loads the trainer module from beside the executable
add_dependencies(ctap ctap_train_module)
