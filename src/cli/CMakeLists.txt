find_package(CLI11 REQUIRED)
add_executable(ctap main.cpp check.cpp)
set_target_properties(ctap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(ctap PRIVATE ctap::model CLI11::CLI11 nlohmann_json::nlohmann_json ctap_warnings)
