find_package(CLI11 REQUIRED)
# the ctap command: argument parsing and printing over the library (src/api)

add_executable(ctap main.cpp arguments.cpp check.cpp plan.cpp bench_cmd.cpp train_cmd.cpp compare.cpp)
set_target_properties(ctap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(ctap PRIVATE CTAP_VERSION="${PROJECT_VERSION}")
target_link_libraries(ctap PRIVATE ctap_blas_first ctap::ctap ctap::render CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} ctap_warnings)
# `ctap train` loads the trainer module from beside the executable
add_dependencies(ctap ctap_train_module)
# (its own headers, "cli/...", are not the library's: src/ on the include path of its users only)
add_library(ctap_cli_headers INTERFACE)
target_include_directories(ctap_cli_headers INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ctap PRIVATE ctap_cli_headers)
