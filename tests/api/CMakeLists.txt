# The library API (include/paraquad), linked as a program using it would: libparaquad.so.
paraquad_add_gtest(test_api SOURCES test_api.cpp LIBS paraquad::paraquad)
