# ctap_api: the library's facade (planners by name, solve, bench runs, replanning), what other
# projects link as ctap::ctap. It needs libblas ahead of Ceres's ATLAS for every program that links
# it (ctap_blas_first, CMakeLists.txt), so that Ipopt computes the same in every one.
add_library(ctap_api api.cpp options.cpp bench.cpp dynamic_suite.cpp)
add_library(ctap::ctap ALIAS ctap_api)
target_link_libraries(ctap_api PUBLIC ctap::model ctap::sim ctap::optim ctap::sampling ctap::rl
                               ctap::planners
                               PRIVATE ctap_blas_first ${CMAKE_DL_LIBS} ctap_warnings)
target_compile_definitions(ctap_api PRIVATE CTAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
