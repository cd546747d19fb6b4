add_library(paraquad_io STATIC mesh_msh.cpp mesh_vtu.cpp mesh_sections.cpp mesh_model.cpp write_mesh.cpp write_mesh_parts.cpp mesh_ugrid.cpp output_crs.cpp open_boundary.cpp read_poly.cpp read_ogr.cpp ogr_loader.cpp size_raster.cpp region_io.cpp read_text_file.cpp parts_geojson.cpp)
target_link_libraries(paraquad_io PUBLIC paraquad_partition paraquad_quadmesh paraquad_region PRIVATE Boost::headers TBB::tbb ZLIB::ZLIB nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The OGR reader is a module opened on demand (ogr_module.hpp): GDAL is not linked into
# paraquad, which saves every run ~31 MB of resident memory. It lands beside the binary.
# The size rasters (size_raster.cpp) read their bands and transform points through it too.
# It writes UGRID netCDF too (ugrid_module.cpp): libnetcdf is one of GDAL's own libraries.
add_library(paraquad_ogr MODULE ogr_module.cpp raster_module.cpp ugrid_module.cpp)
target_include_directories(paraquad_ogr PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(paraquad_ogr PRIVATE GDAL::GDAL PkgConfig::NETCDF fmt::fmt)
set_target_properties(paraquad_ogr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden)
target_compile_definitions(paraquad_io PRIVATE
  PARAQUAD_OGR_MODULE_BUILD_PATH="$<TARGET_FILE:paraquad_ogr>"
  PARAQUAD_VERSION="${PROJECT_VERSION}")
add_dependencies(paraquad_io paraquad_ogr)
