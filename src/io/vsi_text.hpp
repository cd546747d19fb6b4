// paraquad — reading a whole file through GDAL's virtual file system, so that compressed
// (.gz through /vsigzip/) and remote-free virtual paths work for every reader alike.
#pragma once

#include <string>

namespace paraquad {

/// The whole content of `path` (a ".gz" file is decompressed). Throws InputError naming the
/// file when it cannot be opened or read.
std::string read_text_file(const std::string& path);

}  // namespace paraquad
