add_library(paraquad_render STATIC draw_region.cpp)
target_link_libraries(paraquad_render PUBLIC paraquad_quadmesh paraquad_region PRIVATE PkgConfig::CAIRO)
