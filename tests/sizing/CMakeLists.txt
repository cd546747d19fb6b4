# test_size_raster: the raster size rules (src/io/size_raster.cpp) and draw_size_field
# (src/render). GDAL directly too: the tests write their GeoTIFFs with it; Cairo directly:
# they read the pictures back with cairo_image_surface_create_from_png.
paraquad_add_gtest(test_size_raster SOURCES test_size_raster.cpp
  LIBS paraquad_io paraquad_render GDAL::GDAL PkgConfig::CAIRO)
