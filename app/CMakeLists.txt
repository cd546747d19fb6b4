# The commands (everything but main.cpp) are a library: the executable and the library API
# (src/api) run the same code.
add_library(paraquad_commands STATIC options.cpp progress.cpp report.cpp cmd_info.cpp
  cmd_quality.cpp cmd_mesh.cpp cmd_partition.cpp sizing.cpp huge_pages.cpp)
target_include_directories(paraquad_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(paraquad_commands PUBLIC paraquad_pipeline paraquad_io paraquad_render
  paraquad_region paraquad_quadmesh paraquad_sizing CLI11::CLI11 nlohmann_json::nlohmann_json
  fmt::fmt)
add_executable(paraquad main.cpp)
target_link_libraries(paraquad PRIVATE paraquad_commands paraquad_pipeline_mpi fmt::fmt)
target_compile_definitions(paraquad PRIVATE PARAQUAD_VERSION="${PROJECT_VERSION}")
# The binary lands at build/<preset>/paraquad, where the README and the Makefile say.
set_target_properties(paraquad PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
