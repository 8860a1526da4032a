# ctap_planners: planners composed from the model's modules (the optimizer seeded by the route
# search, and the default planner that picks its seed from the scene).
add_library(ctap_planners route.cpp auto.cpp)
add_library(ctap::planners ALIAS ctap_planners)
target_link_libraries(ctap_planners PUBLIC ctap::optim ctap::sampling PRIVATE ctap_warnings)
