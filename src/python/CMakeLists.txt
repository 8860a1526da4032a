# The Python module `ctap` (pybind11): src/python/ctap/ is the package, module.cpp its compiled
# part ctap._ctap. In the build tree the package is build/python/ctap (PYTHONPATH=build/python);
# installed under lib/python3/dist-packages.
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.6 CONFIG REQUIRED)
pybind11_add_module(ctap_python NO_EXTRAS module.cpp)  # (no LTO: its serial-link warnings)
set(ctap_python_dir ${PROJECT_BINARY_DIR}/python/ctap)
set_target_properties(ctap_python PROPERTIES OUTPUT_NAME _ctap LIBRARY_OUTPUT_DIRECTORY ${ctap_python_dir}
                                             INSTALL_RPATH "$ORIGIN/../../..")
# the BLAS that serves Ipopt is the one the ctap command uses (CMakeLists.txt, ctap_blas_first)
target_link_libraries(ctap_python PRIVATE ctap_blas_first ctap::ctap ctap_warnings)
target_compile_definitions(ctap_python PRIVATE CTAP_VERSION="${PROJECT_VERSION}")
set(ctap_python_files __init__.py _ctap.pyi py.typed)
foreach(f IN LISTS ctap_python_files)
  configure_file(ctap/${f} ${ctap_python_dir}/${f} COPYONLY)
endforeach()
set(CTAP_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE PATH
    "Where the ctap Python package is installed (relative to the prefix)")
install(TARGETS ctap_python LIBRARY DESTINATION ${CTAP_PYTHON_INSTALL_DIR}/ctap)
list(TRANSFORM ctap_python_files PREPEND ctap/)
install(FILES ${ctap_python_files} DESTINATION ${CTAP_PYTHON_INSTALL_DIR}/ctap)
