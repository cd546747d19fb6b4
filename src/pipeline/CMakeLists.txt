file(GLOB PARAQUAD_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(paraquad_pipeline STATIC ${PARAQUAD_PIPELINE_SOURCES})
target_link_libraries(paraquad_pipeline PUBLIC paraquad_partition paraquad_cvt paraquad_quadmesh
  paraquad_region PRIVATE CGAL::CGAL Boost::headers TBB::tbb fmt::fmt)
