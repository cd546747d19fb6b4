# libFuzzer harnesses (see fuzz/README.md). The libraries are instrumented by the `fuzz`
# preset's CMAKE_CXX_FLAGS (fuzzer-no-link); only the harnesses link libFuzzer's main.
function(paraquad_fuzzer name)
  add_executable(${name} ${name}.cpp fuzz_support.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} fmt::fmt)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

paraquad_fuzzer(fuzz_poly paraquad_io)
paraquad_fuzzer(fuzz_msh paraquad_io)
paraquad_fuzzer(fuzz_geojson paraquad_io)
paraquad_fuzzer(fuzz_validate paraquad_region)
paraquad_fuzzer(fuzz_geometry paraquad_quadmesh paraquad_region)
# The GeoJSON harness goes through read_ogr, which dlopens the OGR module.
add_dependencies(fuzz_geojson paraquad_ogr)
