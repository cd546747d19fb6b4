cmake_minimum_required(VERSION 3.25)
project(paraquad VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PARAQUAD_BUILD_TESTS "Build the test suite" ON)
option(PARAQUAD_BUILD_BENCH "Build the benchmarks" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

add_compile_options(-Wall -Wextra)

find_package(PkgConfig REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(CGAL REQUIRED)
find_package(GDAL CONFIG REQUIRED)
find_package(Boost REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Every library of the project: one per pipeline stage (src/<stage>).
add_subdirectory(src/core)
add_subdirectory(src/region)
add_subdirectory(src/quadmesh)
add_subdirectory(src/io)
add_subdirectory(src/render)
add_subdirectory(app)

if(PARAQUAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PARAQUAD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
