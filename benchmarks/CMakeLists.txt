find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
add_executable(ctap_micro micro.cpp)
target_link_libraries(ctap_micro PRIVATE ctap_blas_first ctap::ctap ctap::render ctap::rl benchmark::benchmark ctap_warnings)


add_executable(ctap_warmstart warm_start.cpp)
target_link_libraries(ctap_warmstart PRIVATE ctap_blas_first ctap::ctap ctap::rl CLI11::CLI11 ctap_cli_headers ctap_warnings)

# the soak: many plans in one process, memory sampled, results against fresh processes
add_executable(ctap_soak soak.cpp)
target_link_libraries(ctap_soak PRIVATE ctap_blas_first ctap::ctap ctap::rl CLI11::CLI11 ctap_cli_headers ctap_warnings)

# the hybrid with the optimum as its learned guess: how fast a perfect learned warm start could be
add_executable(ctap_oracle_guess oracle_guess.cpp)
target_link_libraries(ctap_oracle_guess PRIVATE ctap_blas_first ctap::ctap ctap::rl CLI11::CLI11 ctap_cli_headers ctap_warnings)

# other ways through a forest (route seeds avoiding the earlier ones), each solved
add_executable(ctap_route_candidates route_candidates.cpp)
target_link_libraries(ctap_route_candidates PRIVATE ctap_blas_first ctap::ctap CLI11::CLI11 ctap_cli_headers ctap_warnings)
