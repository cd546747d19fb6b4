# test_size_raster: the raster size rules (src/io/size_raster.cpp) and draw_size_field
# (src/render). GDAL directly too: the tests write their GeoTIFFs with it; Cairo directly:
# they read the pictures back with cairo_image_surface_create_from_png.
paraquad_add_gtest(test_size_raster SOURCES test_size_raster.cpp
  LIBS paraquad_io paraquad_render GDAL::GDAL PkgConfig::CAIRO nlohmann_json::nlohmann_json)
add_dependencies(test_size_raster paraquad)
# (tests/quadmesh already has a test_size_field target: the mesher's own size field.)
paraquad_add_gtest(test_grid_size_field SOURCES test_size_field.cpp LIBS paraquad_sizing)
# A development tool (not built by default): size_field_probe FILE.poly H_MIN H_MAX GRADE N [THREADS].
add_executable(size_field_probe EXCLUDE_FROM_ALL size_field_probe.cpp)
target_link_libraries(size_field_probe PRIVATE paraquad_sizing)
target_include_directories(size_field_probe PRIVATE ${PROJECT_SOURCE_DIR}/tests)
