// ogr_module_symbol: finds and opens the OGR reader module (see ogr_module.hpp for why
// GDAL is not linked in).
#include "io/ogr_loader.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "core/error.hpp"

namespace paraquad {

namespace {

/// Where the module may be, in order: $PARAQUAD_OGR_MODULE; beside the file this code is in
/// (libparaquad.so, the Python module's folder, or the binary); beside the running binary
/// and in ../lib from it (an installed paraquad); in the build tree it was built in (tests
/// and benchmarks run from elsewhere).
std::vector<std::string> module_candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("PARAQUAD_OGR_MODULE"); env && *env) paths.emplace_back(env);
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&module_candidates), &info) != 0 && info.dli_fname &&
      std::filesystem::path(info.dli_fname).is_absolute())
    paths.push_back(
        (std::filesystem::path(info.dli_fname).parent_path() / "libparaquad_ogr.so").string());
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back((self.parent_path() / "libparaquad_ogr.so").string());
    paths.push_back((self.parent_path().parent_path() / "lib" / "libparaquad_ogr.so").string());
  }
  paths.emplace_back(PARAQUAD_OGR_MODULE_BUILD_PATH);
  return paths;
}

}  // namespace

void* ogr_module_symbol(const std::string& file, const char* symbol) {
  static std::once_flag once;
  static void* handle = nullptr;
  static std::string why;
  std::call_once(once, [] {
    for (const auto& path : module_candidates()) {
      if (!std::filesystem::exists(path)) {
        why += fmt::format("\n  {}: not found", path);
        continue;
      }
      // RTLD_LOCAL: GDAL's symbols stay out of the global namespace; the handle is kept
      // open for the life of the process.
      handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle) {
        why = path;  // from now on: where the module was loaded from
        return;
      }
      why += fmt::format("\n  {}: {}", path, dlerror());
    }
  });
  if (!handle)
    throw InputError(fmt::format(
        "{}: needs paraquad's GDAL module (GIS files, rasters, UGRID netCDF), which cannot be "
        "loaded (set PARAQUAD_OGR_MODULE to libparaquad_ogr.so):{}",
        file, why));
  if (void* f = dlsym(handle, symbol)) return f;
  throw InputError(fmt::format(
      "{}: paraquad's GDAL module {} has no symbol {} (set PARAQUAD_OGR_MODULE to the "
      "libparaquad_ogr.so of this build)",
      file, why, symbol));
}

}  // namespace paraquad
