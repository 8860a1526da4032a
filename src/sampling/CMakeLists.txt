# ctap_sampling: OMPL planning in configuration space and Ceres configuration repair (both private).
find_package(ompl REQUIRED)
find_package(Ceres REQUIRED)
add_library(ctap_sampling sampler.cpp repair.cpp route.cpp corridor.cpp forest.cpp)
add_library(ctap::sampling ALIAS ctap_sampling)
target_include_directories(ctap_sampling SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ctap_sampling PUBLIC ctap::sim PRIVATE ${OMPL_LIBRARIES} Ceres::ceres ctap_warnings)
