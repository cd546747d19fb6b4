paraquad_add_gtest(test_quality SOURCES test_quality.cpp LIBS paraquad_quadmesh)
paraquad_add_gtest(test_mesher SOURCES test_mesher.cpp LIBS paraquad_quadmesh)
# A development tool (not built by default): mesher_probe FILE.poly SIZE [prepared].
add_executable(mesher_probe EXCLUDE_FROM_ALL mesher_probe.cpp)
target_link_libraries(mesher_probe PRIVATE paraquad_quadmesh)
paraquad_add_gtest(test_clean_topology SOURCES test_clean_topology.cpp LIBS paraquad_quadmesh)
paraquad_add_gtest(test_optimize_jointly SOURCES test_optimize_jointly.cpp LIBS paraquad_quadmesh)
paraquad_add_gtest(test_lattice_core SOURCES test_lattice_core.cpp LIBS paraquad_quadmesh)
paraquad_add_gtest(test_mend_quads SOURCES test_mend_quads.cpp LIBS paraquad_quadmesh)
