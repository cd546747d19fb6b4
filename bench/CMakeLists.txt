find_package(benchmark REQUIRED)
# Each benchmark: bench_<name>.cpp, Google Benchmark, linked against the stages it times.
function(paraquad_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(bench_${name} bench_${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_compile_definitions(bench_${name} PRIVATE PARAQUAD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endfunction()
paraquad_add_benchmark(render LIBS paraquad_render)
