add_library(paraquad_region STATIC region.cpp)
target_link_libraries(paraquad_region PUBLIC paraquad_core)
