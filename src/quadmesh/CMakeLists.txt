add_library(paraquad_quadmesh STATIC quality.cpp)
target_link_libraries(paraquad_quadmesh PUBLIC paraquad_region PRIVATE CGAL::CGAL Boost::headers fmt::fmt)
