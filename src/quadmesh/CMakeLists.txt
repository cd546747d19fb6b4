add_library(paraquad_quadmesh STATIC quality.cpp prepare_boundary.cpp boundary_spacing.cpp interior_points.cpp lattice_core.cpp triangulate.cpp merge_triangles.cpp close_triangles.cpp smooth.cpp optimize_quads.cpp optimize_jointly.cpp rotate_edges.cpp clean_topology.cpp mesher.cpp)
target_link_libraries(paraquad_quadmesh PUBLIC paraquad_region PRIVATE CGAL::CGAL Boost::headers fmt::fmt)
