add_library(paraquad_render STATIC canvas.cpp draw_region.cpp draw_mesh.cpp draw_partition.cpp draw_size_field.cpp)
target_link_libraries(paraquad_render PUBLIC paraquad_partition paraquad_quadmesh paraquad_region PRIVATE PkgConfig::CAIRO)
