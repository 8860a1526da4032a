# ctap_optim: direct transcription of the CTAP planning problem, solved with Ipopt (private).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(ctap_optim nlp.cpp blocks.cpp transcription.cpp multipliers.cpp redundancy.cpp knot_banded_matrix.cpp kkt_solver.cpp ipopt_solver.cpp screening.cpp outcome.cpp)
add_library(ctap::optim ALIAS ctap_optim)
target_link_libraries(ctap_optim PUBLIC ctap::sim PRIVATE PkgConfig::IPOPT amd ldl ctap_warnings)
