add_executable(paraquad main.cpp huge_pages.cpp options.cpp progress.cpp report.cpp cmd_info.cpp cmd_quality.cpp cmd_mesh.cpp cmd_partition.cpp sizing.cpp)
target_link_libraries(paraquad PRIVATE paraquad_pipeline_mpi paraquad_pipeline paraquad_io paraquad_render paraquad_region paraquad_quadmesh paraquad_sizing
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(paraquad PRIVATE PARAQUAD_VERSION="${PROJECT_VERSION}")
# The binary lands at build/<preset>/paraquad, where the README and the Makefile say.
set_target_properties(paraquad PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
