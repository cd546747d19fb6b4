# (tests/quadmesh already has a test_size_field target: the mesher's own size field.)
paraquad_add_gtest(test_grid_size_field SOURCES test_size_field.cpp LIBS paraquad_sizing)
# A development tool (not built by default): size_field_probe FILE.poly H_MIN H_MAX GRADE N [THREADS].
add_executable(size_field_probe EXCLUDE_FROM_ALL size_field_probe.cpp)
target_link_libraries(size_field_probe PRIVATE paraquad_sizing)
target_include_directories(size_field_probe PRIVATE ${PROJECT_SOURCE_DIR}/tests)
