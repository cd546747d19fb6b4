file(GLOB PARAQUAD_PARTITION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# COIN-OR CBC (Debian coinor-libcbc-dev) for --method exact (exact_partition.cpp).
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
add_library(paraquad_partition STATIC ${PARAQUAD_PARTITION_SOURCES})
target_link_libraries(paraquad_partition PUBLIC paraquad_tessellation paraquad_region
  PRIVATE CGAL::CGAL Boost::headers TBB::tbb paraquad::metis fmt::fmt PkgConfig::CBC)
