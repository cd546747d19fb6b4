add_library(paraquad_region STATIC region.cpp validate.cpp builtin.cpp sizing.cpp)
target_link_libraries(paraquad_region PUBLIC paraquad_core PRIVATE CGAL::CGAL Boost::headers)
