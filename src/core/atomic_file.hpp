// paraquad — writing an output file so that a failure never leaves a partial file.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>

namespace paraquad {

/// Calls `write(stream)` on a temporary file beside `path`, then renames it onto `path`.
/// On any exception (from `write` or from the file system) the temporary file is removed
/// and the exception propagates; `path` is then untouched. Throws InternalError when the
/// file cannot be created or written.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, bool binary = true);

/// Like write_file_atomically, for writers that need a file name (Cairo, GDAL):
/// `write(tmp_path)` must create tmp_path; it is renamed onto `path` on success.
void write_path_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& write);

}  // namespace paraquad
