/// @file paraquad/export.hpp
/// PARAQUAD_API marks what libparaquad.so exports (it is built with hidden visibility).
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define PARAQUAD_API __attribute__((visibility("default")))
#else
#define PARAQUAD_API
#endif
