# (tests/quadmesh already has a test_size_field target: the mesher's own size field.)
paraquad_add_gtest(test_grid_size_field SOURCES test_size_field.cpp LIBS paraquad_sizing)
