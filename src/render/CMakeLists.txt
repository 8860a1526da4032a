find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(ZLIB REQUIRED)
# three.js for the HTML viewer (Debian's libjs-three), read when a page is written
find_path(CTAP_THREE_DIR three.min.js PATHS /usr/share/javascript/three
          DOC "three.js (three.min.js, examples/js/controls/OrbitControls.js) for the HTML viewer")
if(NOT CTAP_THREE_DIR)
  set(CTAP_THREE_DIR /usr/share/javascript/three)  # (its absence is reported when a page is written)
endif()
# the viewer's script as a C++ string (viewer.js stays a plain script file)
file(READ viewer.js ctap_viewer_js)
configure_file(viewer_js.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/render/viewer_js.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS viewer.js)
# ctap_render: pictures, SVG charts and plan views, the HTML viewer, and MuJoCo frames to PNG
# (EGL, headless).
add_library(ctap_render svg.cpp html.cpp report.cpp render.cpp)
add_library(ctap::render ALIAS ctap_render)
target_include_directories(ctap_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(ctap_render PRIVATE CTAP_THREE_DIR="${CTAP_THREE_DIR}")
target_link_libraries(ctap_render PUBLIC ctap::sim PRIVATE mujoco::mujoco OpenGL::EGL ZLIB::ZLIB
                                  ctap_warnings)
