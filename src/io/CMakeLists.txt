add_library(paraquad_io STATIC mesh_msh.cpp mesh_vtu.cpp mesh_sections.cpp write_mesh.cpp write_mesh_parts.cpp read_poly.cpp read_ogr.cpp region_io.cpp vsi_text.cpp parts_geojson.cpp)
target_link_libraries(paraquad_io PUBLIC paraquad_partition paraquad_quadmesh paraquad_region PRIVATE GDAL::GDAL nlohmann_json::nlohmann_json)
