# The pipeline after the partition, written once (distributed.hpp) against the Exchange
# interface (exchange.hpp): paraquad_pipeline runs it in one process, paraquad_pipeline_mpi
# adds the MPI implementation (mpi_exchange.cpp, the only source that includes mpi.h).
file(GLOB PARAQUAD_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM PARAQUAD_PIPELINE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_exchange.cpp)
add_library(paraquad_pipeline STATIC ${PARAQUAD_PIPELINE_SOURCES})
target_link_libraries(paraquad_pipeline PUBLIC paraquad_partition paraquad_cvt paraquad_quadmesh
  paraquad_region paraquad_io PRIVATE CGAL::CGAL Boost::headers TBB::tbb fmt::fmt)
add_library(paraquad_pipeline_mpi STATIC mpi_exchange.cpp)
target_link_libraries(paraquad_pipeline_mpi PUBLIC paraquad_pipeline MPI::MPI_CXX PRIVATE fmt::fmt)
