// paraquad — reading a whole text file, plain or gzip-compressed (.gz), through zlib.
#pragma once

#include <string>

namespace paraquad {

/// Throws InputError when `path` is not a file the program can read, saying which: "<path>:
/// no such file", "<path>: is a directory, not a file" (unless `directory_ok`: GDAL reads
/// some datasets from a directory), or "<path>: cannot be read: <reason>". The readers call
/// it first, so that a mistyped name is reported as such rather than as a format error.
void check_input_file(const std::string& path, bool directory_ok = false);

/// The whole content of `path` (a ".gz" file is decompressed). Throws InputError naming the
/// file when it cannot be opened or read.
std::string read_text_file(const std::string& path);

}  // namespace paraquad
