# ctap_sim: the MuJoCo simulation, plan execution and the judge (MuJoCo private to it).
add_library(ctap_sim simulator.cpp result.cpp)
add_library(ctap::sim ALIAS ctap_sim)
target_link_libraries(ctap_sim PUBLIC ctap::model PRIVATE mujoco::mujoco ctap_warnings)
