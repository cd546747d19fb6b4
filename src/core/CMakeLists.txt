add_library(paraquad_core STATIC atomic_file.cpp resources.cpp)
target_include_directories(paraquad_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(paraquad_core PUBLIC fmt::fmt)
