add_library(paraquad_region STATIC region.cpp validate.cpp builtin.cpp sizing.cpp water_region.cpp)
target_link_libraries(paraquad_region PUBLIC paraquad_core PRIVATE CGAL::CGAL Boost::headers)
