add_library(paraquad_region STATIC region.cpp validate.cpp builtin.cpp sizing.cpp water_region.cpp)
target_link_libraries(paraquad_region PUBLIC paraquad_core PRIVATE CGAL::CGAL Boost::headers)
# CGAL's Arrangement_2 iterators (under the Boolean set operations of water_region.cpp) cast
# their base faces to the derived face type, which UBSan's vptr check reports as a bad
# downcast in CGAL's headers. That check alone is off for this file; every other check of
# the sanitized builds stays on for it.
set_source_files_properties(water_region.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr")
