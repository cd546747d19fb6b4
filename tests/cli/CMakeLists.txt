paraquad_add_gtest(test_cli SOURCES test_validation_cli.cpp test_info_cli.cpp test_quality_cli.cpp test_mesh_cli.cpp test_partition_cli.cpp test_mpi_cli.cpp)
add_dependencies(test_cli paraquad)
