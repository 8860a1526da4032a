# cmake --install: the libraries, public headers under include/ctap/ (included as <ctap/...>), the ctap command and its
# trainer module, the shipped policy and scenarios, a CMake package (ctap::ctap and the modules'
# targets) and ctap.pc.
include(CMakePackageConfigHelpers)
set(ctap_libraries ctap_model ctap_sim ctap_render ctap_optim ctap_sampling ctap_rl ctap_planners ctap_api)
set_target_properties(ctap_model PROPERTIES EXPORT_NAME model)
set_target_properties(ctap_sim PROPERTIES EXPORT_NAME sim)
set_target_properties(ctap_render PROPERTIES EXPORT_NAME render)
set_target_properties(ctap_optim PROPERTIES EXPORT_NAME optim)
set_target_properties(ctap_sampling PROPERTIES EXPORT_NAME sampling)
set_target_properties(ctap_rl PROPERTIES EXPORT_NAME rl)
set_target_properties(ctap_planners PROPERTIES EXPORT_NAME planners)
set_target_properties(ctap_api PROPERTIES EXPORT_NAME ctap)
foreach(t IN LISTS ctap_libraries)
  set_target_properties(${t} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
endforeach()
install(TARGETS ${ctap_libraries} EXPORT ctapTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# (the trainer library, with libtorch, is installed for the module only; it is not exported)
install(TARGETS ctap_rl_trainer LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
                                ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ctap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ctap_train_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/ctap)
# the public headers, as <ctap/MODULE/NAME.hpp>: every header but those internal to a module's
# sources (parsers' helpers, the KKT solver, the optimizer's warm starts, the trainer, a
# planner's tuning, the command line)
set(ctap_private_headers model/json_reader.hpp model/yaml.hpp optim/kkt_solver.hpp
                         optim/multipliers.hpp optim/screening.hpp optim/warm_start.hpp
                         optim/redundancy.hpp optim/knot_banded_matrix.hpp rl/trainer.hpp rl/trainer_base.hpp
                         rl/gae.hpp
                         rl/train_module.hpp)
foreach(dir model sim render optim sampling rl planners api)
  file(GLOB headers RELATIVE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/${dir}/*.hpp)
  list(REMOVE_ITEM headers ${ctap_private_headers})
  foreach(h IN LISTS headers)
    install(FILES ${PROJECT_SOURCE_DIR}/src/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ctap/${dir})
  endforeach()
endforeach()
# every shipped policy (data/policy*/policy.ctp), one folder per team
file(GLOB ctap_policies RELATIVE ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/data/policy*/policy.ctp)
foreach(policy ${ctap_policies})
  get_filename_component(team ${policy} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/data/${policy} DESTINATION ${CMAKE_INSTALL_DATADIR}/ctap/data/${team})
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/ctap/data)

set(ctap_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ctap)
install(EXPORT ctapTargets NAMESPACE ctap:: DESTINATION ${ctap_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ctapConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/ctapConfig.cmake INSTALL_DESTINATION ${ctap_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ctapConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ctapConfig.cmake ${PROJECT_BINARY_DIR}/ctapConfigVersion.cmake
        DESTINATION ${ctap_cmake_dir})
configure_file(${PROJECT_SOURCE_DIR}/cmake/ctap.pc.in ${PROJECT_BINARY_DIR}/ctap.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ctap.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
