add_library(paraquad_io STATIC mesh_msh.cpp)
target_link_libraries(paraquad_io PUBLIC paraquad_quadmesh paraquad_region PRIVATE GDAL::GDAL nlohmann_json::nlohmann_json)
