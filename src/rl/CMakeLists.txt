# ctap_rl: the deployed policy (Eigen only), decentralized execution, the learned planner, the
# training configuration.
add_library(ctap_rl env.cpp guide.cpp policy.cpp team.cpp rollout.cpp train_config.cpp)
add_library(ctap::rl ALIAS ctap_rl)
find_package(Threads REQUIRED)
target_link_libraries(ctap_rl PUBLIC ctap::sim Threads::Threads PRIVATE ctap_warnings)

# ctap_rl_trainer: MATD3 and MAPPO training (libtorch, private to this target)
find_package(Torch REQUIRED)
add_library(ctap_rl_trainer trainer.cpp matd3.cpp mappo.cpp)
add_library(ctap::rl_trainer ALIAS ctap_rl_trainer)
target_link_libraries(ctap_rl_trainer PUBLIC ctap::rl PRIVATE ctap::render ${TORCH_LIBRARIES} ctap_warnings)

# libctap_train.so: the trainer behind `ctap train`, loaded at run time so that nothing else
# maps libtorch (train_module.hpp)
add_library(ctap_train_module MODULE train_module.cpp)
set_target_properties(ctap_train_module PROPERTIES OUTPUT_NAME ctap_train
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(ctap_train_module PRIVATE ctap_rl_trainer ctap_warnings)
