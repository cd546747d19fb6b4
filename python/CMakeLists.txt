# The Python module `paraquad`: a thin pybind11 binding (_paraquad) of the library API
# (libparaquad.so), and the pure-Python package around it (paraquad/__init__.py). Both land
# in build/<preset>/python/paraquad, so that PYTHONPATH=build/<preset>/python imports it;
# setup.py (pip install) builds the same target and copies that folder.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set(PARAQUAD_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/paraquad)
pybind11_add_module(paraquad_python src/module.cpp)
target_link_libraries(paraquad_python PRIVATE paraquad_library)
# Beside the package's copies of libparaquad.so and its GDAL module ($ORIGIN), as pip
# installs them.
set_target_properties(paraquad_python PROPERTIES OUTPUT_NAME _paraquad
  LIBRARY_OUTPUT_DIRECTORY ${PARAQUAD_PYTHON_PACKAGE_DIR}
  BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN")
add_custom_command(TARGET paraquad_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/paraquad/__init__.py
          ${PARAQUAD_PYTHON_PACKAGE_DIR}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:paraquad_library>
          ${PARAQUAD_PYTHON_PACKAGE_DIR}/$<TARGET_SONAME_FILE_NAME:paraquad_library>
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:paraquad_ogr>
          ${PARAQUAD_PYTHON_PACKAGE_DIR}/libparaquad_ogr.so
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/paraquad/__init__.py)
add_dependencies(paraquad_python paraquad_ogr)
