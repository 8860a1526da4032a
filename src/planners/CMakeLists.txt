# ctap_planners: every planner, one per file (planner.hpp is their interface). They compose the
# model's modules: the optimizer (optim), the sampling and route searches (sampling), the learned
# agents (rl).
add_library(ctap_planners opt.cpp opt_route.cpp opt_ompl.cpp ompl.cpp auto.cpp marl.cpp hybrid.cpp
                          replan.cpp by_team.cpp)
add_library(ctap::planners ALIAS ctap_planners)
target_link_libraries(ctap_planners PUBLIC ctap::optim ctap::sampling ctap::rl PRIVATE ctap_warnings)
