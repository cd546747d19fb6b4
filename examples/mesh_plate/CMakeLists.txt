# A program using the installed paraquad package (cmake --install), built on its own:
#   cmake -S examples/mesh_plate -B build/example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(mesh_plate LANGUAGES CXX)
find_package(paraquad 0.1 CONFIG REQUIRED)
add_executable(mesh_plate main.cpp)
target_link_libraries(mesh_plate PRIVATE paraquad::paraquad)
