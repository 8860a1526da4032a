# ctap_model: the physical model every module speaks (geometry, robot, statics, configurations,
# trajectories, scenarios and the files they come from). No simulator, no solver.
add_library(ctap_model
  geometry.cpp
  stopwatch.cpp
  obstacle.cpp
  robot.cpp
  statics.cpp
  configuration.cpp
  lower_bound.cpp
  trajectory.cpp
  scenario.cpp
  suite.cpp
  yaml.cpp
  coltrans.cpp
)
add_library(ctap::model ALIAS ctap_model)
target_include_directories(ctap_model PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ctap_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE fcl ctap_warnings)
