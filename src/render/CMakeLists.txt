find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(ZLIB REQUIRED)
# ctap_render: pictures, SVG charts and plan views, and MuJoCo frames to PNG (EGL, headless).
add_library(ctap_render svg.cpp render.cpp)
add_library(ctap::render ALIAS ctap_render)
target_link_libraries(ctap_render PUBLIC ctap::sim PRIVATE mujoco::mujoco OpenGL::EGL ZLIB::ZLIB
                                  ctap_warnings)
