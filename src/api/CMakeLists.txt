# libparaquad.so: the library API (include/paraquad) over the stages and the commands, which
# are linked in whole and kept out of its exported symbols (--exclude-libs): a program using
# the library sees the public headers' functions and nothing of CGAL, Boost, TBB or GDAL.
add_library(paraquad_library SHARED region.cpp mesh.cpp partition.cpp run_command.cpp)
add_library(paraquad::paraquad ALIAS paraquad_library)
target_include_directories(paraquad_library PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(paraquad_library PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(paraquad_library PRIVATE paraquad_commands paraquad_pipeline fmt::fmt
  nlohmann_json::nlohmann_json CLI11::CLI11)
target_link_options(paraquad_library PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
target_compile_definitions(paraquad_library PRIVATE PARAQUAD_VERSION="${PROJECT_VERSION}")
target_compile_features(paraquad_library PUBLIC cxx_std_20)
# Beside the GDAL module (libparaquad_ogr.so), which the library looks for in its own folder.
set_target_properties(paraquad_library PROPERTIES OUTPUT_NAME paraquad EXPORT_NAME paraquad
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# The CMake package: cmake --install puts the headers, libparaquad.so, its GDAL module and
# paraquadConfig.cmake + paraquadConfigVersion.cmake under the prefix; find_package(paraquad
# CONFIG REQUIRED) then gives paraquad::paraquad. Its dependencies are the shared library's
# own (found by the dynamic linker): the public headers need nothing but the standard library.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS paraquad_library EXPORT paraquadTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS paraquad_ogr LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS paraquad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/paraquad DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT paraquadTargets NAMESPACE paraquad::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/paraquad)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/paraquadConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/paraquadConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/paraquad)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/paraquadConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/paraquadConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/paraquadConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/paraquad)
