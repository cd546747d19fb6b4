paraquad_add_gtest(test_io SOURCES test_mesh_io.cpp
  LIBS paraquad_io paraquad_quadmesh nlohmann_json::nlohmann_json fmt::fmt)
paraquad_add_gtest(test_reader_limits SOURCES test_reader_limits.cpp
  LIBS paraquad_io fmt::fmt)
