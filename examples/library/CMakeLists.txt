# Another project using ctap as a library: find_package(ctap) from an install (the default;
# -DCMAKE_PREFIX_PATH=PREFIX), or add_subdirectory of a source tree (-DCTAP_SOURCE_DIR=DIR).
cmake_minimum_required(VERSION 3.20)
project(ctap_library_example LANGUAGES CXX)
set(CTAP_SOURCE_DIR "" CACHE PATH "a ctap source tree to build with this project (empty: an install)")
if(CTAP_SOURCE_DIR)
  set(CTAP_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(CTAP_PYTHON OFF CACHE BOOL "" FORCE)
  add_subdirectory(${CTAP_SOURCE_DIR} ctap EXCLUDE_FROM_ALL)
else()
  find_package(ctap 0.1 CONFIG REQUIRED)
endif()
add_executable(plan_realworld main.cpp)
target_link_libraries(plan_realworld PRIVATE ctap::ctap)
