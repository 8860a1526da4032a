find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(ZLIB REQUIRED)
# ctap_model: the vocabulary every module speaks (robot, scenario, geometry, statics, trajectory).
add_library(ctap_model
  geometry.cpp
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
  simulator.cpp
  result.cpp
  env.cpp
  svg.cpp
  render.cpp
)
add_library(ctap::model ALIAS ctap_model)
target_include_directories(ctap_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(ctap_model PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                 PRIVATE fcl mujoco::mujoco OpenGL::EGL ZLIB::ZLIB ctap_warnings)
