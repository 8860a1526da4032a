cmake_minimum_required(VERSION 3.20)
project(ctap VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# the libraries go into loadable modules too (the trainer module, the Python module)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CTAP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CTAP_WERROR "Treat warnings as errors" OFF)
# AddressSanitizer and UndefinedBehaviorSanitizer on everything built (scripts/sanitize.sh)
option(CTAP_SANITIZE "Build with ASan and UBSan" OFF)
# libFuzzer programs for every parser, with clang (tests/fuzz/README.md)
option(CTAP_FUZZ "Build the fuzz targets (clang)" OFF)
if(CTAP_SANITIZE OR CTAP_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CTAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CTAP_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# warnings for the project's own targets (third-party headers come in as SYSTEM)
add_library(ctap_warnings INTERFACE)
target_compile_options(ctap_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                               $<$<BOOL:${CTAP_WERROR}>:-Werror>)

# BLAS: Ceres pulls in ATLAS (libf77blas), which would then serve every sgemm_/dgemm_ call in the
# process (libtorch's and MUMPS's) ahead of OpenBLAS. Executables put the system libblas.so.3
# (OpenBLAS through Debian's alternatives, see scripts/setup.sh) first in their load order.
add_library(ctap_blas_first INTERFACE)
target_link_options(ctap_blas_first INTERFACE "LINKER:--push-state,--no-as-needed,-lblas,--pop-state")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fcl REQUIRED)
find_package(mujoco REQUIRED)

add_subdirectory(src/model)
add_subdirectory(src/optim)
add_subdirectory(src/sampling)
add_subdirectory(src/rl)
add_subdirectory(src/cli)
add_subdirectory(benchmarks)

if(CTAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CTAP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
