paraquad_add_gtest(test_pipeline SOURCES test_pipeline.cpp LIBS paraquad_pipeline paraquad_io)
paraquad_add_gtest(test_partition_random SOURCES test_partition_random.cpp LIBS paraquad_pipeline paraquad_io)
paraquad_add_gtest(test_subregions SOURCES test_subregions.cpp LIBS paraquad_pipeline paraquad_io)
paraquad_add_gtest(test_subregion_passes SOURCES test_subregion_passes.cpp LIBS paraquad_pipeline)

# The engine alone (InProcessExchange, tests registered one by one) and under mpirun on 2
# and 3 processes (MpiExchange; --oversubscribe: this machine may have fewer cores).
add_executable(test_engine test_engine.cpp)
target_link_libraries(test_engine PRIVATE paraquad_pipeline_mpi paraquad_io GTest::gtest GTest::gmock)
target_include_directories(test_engine PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
find_program(PARAQUAD_MPIRUN mpirun REQUIRED)
foreach(np 2 3)
  add_test(NAME EngineMpi.SameBytesOn${np}Processes
           COMMAND ${PARAQUAD_MPIRUN} --oversubscribe -np ${np} $<TARGET_FILE:test_engine>)
  set_tests_properties(EngineMpi.SameBytesOn${np}Processes PROPERTIES TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()
paraquad_add_gtest(test_fidelity SOURCES test_fidelity.cpp LIBS paraquad_pipeline paraquad_io)
paraquad_add_gtest(test_seamless SOURCES test_seamless.cpp LIBS paraquad_pipeline paraquad_io)
