# One file per function family; every .cpp of the folder belongs to the stage library.
file(GLOB PARAQUAD_CVT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(paraquad_cvt STATIC ${PARAQUAD_CVT_SOURCES})
target_link_libraries(paraquad_cvt PUBLIC paraquad_region paraquad_tessellation PRIVATE CGAL::CGAL Boost::headers TBB::tbb
  paraquad::lbfgs fmt::fmt)
