# Another project using ctap as a library: add_subdirectory, link ctap::ctap, call ctap::solve.
cmake_minimum_required(VERSION 3.20)
project(ctap_library_example LANGUAGES CXX)
set(CTAP_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "ctap source tree")
set(CTAP_BUILD_TESTS OFF CACHE BOOL "" FORCE)
add_subdirectory(${CTAP_SOURCE_DIR} ctap EXCLUDE_FROM_ALL)
add_executable(plan_realworld main.cpp)
target_link_libraries(plan_realworld PRIVATE ctap::ctap)
