# One GoogleTest binary per test_*.cpp of this folder.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${tests})
  get_filename_component(name ${src} NAME_WE)
  paraquad_add_gtest(${name} SOURCES ${src} LIBS paraquad_partition paraquad_cvt paraquad_io paraquad_render)
endforeach()
