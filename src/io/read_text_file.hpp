// paraquad — reading a whole text file, plain or gzip-compressed (.gz), through zlib.
#pragma once

#include <string>

namespace paraquad {

/// The whole content of `path` (a ".gz" file is decompressed). Throws InputError naming the
/// file when it cannot be opened or read.
std::string read_text_file(const std::string& path);

}  // namespace paraquad
