// paraquad — what the files of the OGR reader module (ogr_module.cpp, raster_module.cpp)
// share. GDAL headers: include only from the module's sources.
#pragma once

#include <cpl_conv.h>
#include <fmt/format.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <string>

namespace paraquad::ogr_module {

struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};

/// A CRS as the user knows it: "AUTHORITY:CODE" when it has one, else its PROJ string.
inline std::string crs_name(const OGRSpatialReference& srs) {
  const char* auth = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (auth && code) return fmt::format("{}:{}", auth, code);
  char* proj4 = nullptr;
  std::string name;
  if (srs.exportToProj4(&proj4) == OGRERR_NONE && proj4) name = proj4;
  CPLFree(proj4);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return name;
}

}  // namespace paraquad::ogr_module
