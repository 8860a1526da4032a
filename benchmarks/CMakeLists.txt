find_package(benchmark REQUIRED)
add_executable(ctap_micro micro.cpp)
target_link_libraries(ctap_micro PRIVATE ctap_blas_first ctap::ctap ctap::rl benchmark::benchmark ctap_warnings)


add_executable(ctap_warmstart warm_start.cpp)
target_link_libraries(ctap_warmstart PRIVATE ctap_blas_first ctap::ctap ctap::rl ctap_warnings)
