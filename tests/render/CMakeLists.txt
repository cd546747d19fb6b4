# Cairo directly too: the tests read the pictures back with cairo_image_surface_create_from_png.
paraquad_add_gtest(test_render SOURCES test_render.cpp LIBS paraquad_render PkgConfig::CAIRO)
paraquad_add_gtest(test_draw_partition SOURCES test_draw_partition.cpp LIBS paraquad_render PkgConfig::CAIRO)
