// paraquad — loading the OGR reader module (libparaquad_ogr.so, io/ogr_module.hpp) on
// first use: read_ogr and the raster size rules (size_raster.cpp) find its entry points here.
#pragma once

#include <string>

namespace paraquad {

/// The module's entry point `symbol`, the module loaded once per process (thread-safe).
/// Throws InputError naming `file` (the input that needs it) and every place tried when
/// the module cannot be loaded or lacks the symbol.
void* ogr_module_symbol(const std::string& file, const char* symbol);

}  // namespace paraquad
