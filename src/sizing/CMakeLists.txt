# size_raster.cpp (raster_size_rule, wavelength_size_rule) joins this list at the merge.
add_library(paraquad_sizing STATIC size_field.cpp gradation.cpp feature_size.cpp region_index.cpp nearest_sites.cpp
  estimated_quads.cpp)
target_link_libraries(paraquad_sizing PUBLIC paraquad_region PRIVATE Boost::headers TBB::tbb fmt::fmt)
