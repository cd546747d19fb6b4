// read_ogr: opens the OGR reader module (libparaquad_ogr.so) on first use and builds the
// Region from the rings it returns (see ogr_module.hpp for why GDAL is not linked in).
#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "core/error.hpp"
#include "io/ogr_module.hpp"
#include "io/region_io.hpp"

namespace paraquad {

namespace {

/// Where the module may be, in order: $PARAQUAD_OGR_MODULE; beside the running binary;
/// in the build tree it was built in (tests and benchmarks run from elsewhere).
std::vector<std::string> module_candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("PARAQUAD_OGR_MODULE"); env && *env) paths.emplace_back(env);
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back((self.parent_path() / "libparaquad_ogr.so").string());
  paths.emplace_back(PARAQUAD_OGR_MODULE_BUILD_PATH);
  return paths;
}

/// The module's entry point, loaded once per process (thread-safe). Throws InputError
/// naming `file` and every place tried when the module cannot be loaded.
ogr_module::ReadFunction load_reader(const std::string& file) {
  static std::once_flag once;
  static ogr_module::ReadFunction reader = nullptr;
  static std::string why;
  std::call_once(once, [] {
    for (const auto& path : module_candidates()) {
      if (!std::filesystem::exists(path)) {
        why += fmt::format("\n  {}: not found", path);
        continue;
      }
      // RTLD_LOCAL: GDAL's symbols stay out of the global namespace; the handle is kept
      // open for the life of the process.
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        why += fmt::format("\n  {}: {}", path, dlerror());
        continue;
      }
      if (auto* f = dlsym(handle, ogr_module::kReadSymbol)) {
        reader = reinterpret_cast<ogr_module::ReadFunction>(f);
        return;
      }
      why += fmt::format("\n  {}: no symbol {}", path, ogr_module::kReadSymbol);
    }
  });
  if (!reader)
    throw InputError(fmt::format(
        "{}: cannot read a GIS file: paraquad's GDAL reader module cannot be loaded (set "
        "PARAQUAD_OGR_MODULE to libparaquad_ogr.so):{}",
        file, why));
  return reader;
}

}  // namespace

Region read_ogr(const std::string& path, const RegionReadOptions& options, const Context& ctx) {
  ogr_module::Result result;
  load_reader(path)(path.c_str(), options.layer.c_str(), options.target_crs.c_str(), &result);
  for (const auto& note : result.notes) ctx.log(note);
  if (!result.error.empty()) throw InputError(result.error);
  Region region;
  region.source = path;
  region.crs = result.crs;
  for (const auto& ring : result.rings) {
    region.begin_ring(ring.is_hole, {ring.feature, ring.polygon, ring.ring});
    const auto n = static_cast<std::int64_t>(ring.xy.size() / 2);
    for (std::int64_t i = 0; i < n; ++i)
      region.add_point({ring.xy[2 * i], ring.xy[2 * i + 1]}, 1, i);
    region.end_ring();
  }
  return region;
}

}  // namespace paraquad
