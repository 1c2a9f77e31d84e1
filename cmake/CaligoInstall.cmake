# Install rules: the libraries as a CMake package (find_package(caligo) gives caligo::core,
# caligo::geodesy, caligo::raster, caligo::protocol, caligo::calligraphic, caligo::firmware, caligo::host,
# caligo::airports, caligo::emulator, caligo::viewer), a pkg-config file (caligo.pc), the public headers, the caligo executable and the docs.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CALIGO_MODULES core geodesy raster protocol calligraphic firmware host airports setup emulator viewer)
set(CALIGO_HEADER_DIRS core geodesy raster protocol calligraphic firmware_stubs host airports setup emulator viewer)
set(CALIGO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/caligo)

foreach(module IN LISTS CALIGO_MODULES)
  set_target_properties(caligo_${module} PROPERTIES EXPORT_NAME ${module})
  target_include_directories(caligo_${module} PUBLIC
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS caligo_${module} EXPORT caligoTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
foreach(dir IN LISTS CALIGO_HEADER_DIRS)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(TARGETS caligo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT caligoTargets NAMESPACE caligo:: DESTINATION ${CALIGO_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/caligoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/caligoConfig.cmake INSTALL_DESTINATION ${CALIGO_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/caligoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/caligoConfig.cmake ${PROJECT_BINARY_DIR}/caligoConfigVersion.cmake
        DESTINATION ${CALIGO_CMAKE_DIR})

file(RELATIVE_PATH CALIGO_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(${PROJECT_SOURCE_DIR}/cmake/caligo.pc.in ${PROJECT_BINARY_DIR}/caligo.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/caligo.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/protocol/SPEC.md ${PROJECT_SOURCE_DIR}/protocol/caligo.dbc
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/protocol)
