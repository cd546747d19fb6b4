// The UGRID half of the OGR reader module (libparaquad_ogr.so, see ogr_module.hpp): a quad
// mesh as a UGRID-1.0 netCDF file with Delft3D-FM's `mesh2d` names. libnetcdf comes with
// GDAL (its netCDF driver), so it costs the module nothing more; the CRS's WKT and EPSG
// code come from GDAL's OGRSpatialReference.
#include <cpl_error.h>
#include <fmt/format.h>
#include <netcdf.h>
#include <ogr_spatialref.h>

#include <cstdlib>
#include <initializer_list>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/ogr_module.hpp"
#include "io/ogr_module_detail.hpp"

namespace paraquad::ogr_module {

namespace {

struct UgridError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One netCDF call's status: a failure becomes a UgridError naming what was being done.
void nc(int status, const char* what) {
  if (status != NC_NOERR) throw UgridError(fmt::format("{}: {}", what, nc_strerror(status)));
}

void text_attribute(int file, int var, const char* name, const std::string& value) {
  nc(nc_put_att_text(file, var, name, value.size(), value.data()), name);
}

/// Text attributes in the order given (the order they have in the file).
void text_attributes(int file, int var,
                     std::initializer_list<std::pair<const char*, const char*>> attributes) {
  for (const auto& [name, value] : attributes) text_attribute(file, var, name, value);
}

void int_attribute(int file, int var, const char* name, int value) {
  nc(nc_put_att_int(file, var, name, NC_INT, 1, &value), name);
}

void double_attribute(int file, int var, const char* name, double value) {
  nc(nc_put_att_double(file, var, name, NC_DOUBLE, 1, &value), name);
}

/// The CRS as a CF grid-mapping variable's attributes (and whether it is geographic).
struct GridMapping {
  bool known = false, geographic = false;
  int epsg = 0;
  std::string wkt, proj4, name;
  double semi_major = 0, inverse_flattening = 0;
};

GridMapping grid_mapping(const std::string& crs) {
  GridMapping g;
  if (crs.empty()) return g;
  CPLErrorReset();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  OGRSpatialReference srs;
  const bool ok = srs.SetFromUserInput(crs.c_str()) == OGRERR_NONE;
  CPLPopErrorHandler();
  if (!ok) throw UgridError(fmt::format("its CRS {} is not one GDAL knows", crs));
  g.known = true;
  g.geographic = srs.IsGeographic();
  g.name = crs_name(srs);
  const char* auth = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (auth && code && std::string(auth) == "EPSG") g.epsg = std::atoi(code);
  char* text = nullptr;
  const char* options[] = {"FORMAT=WKT1_GDAL", nullptr};
  if (srs.exportToWkt(&text, options) == OGRERR_NONE && text) g.wkt = text;
  CPLFree(text);
  text = nullptr;
  if (srs.exportToProj4(&text) == OGRERR_NONE && text) g.proj4 = text;
  CPLFree(text);
  while (!g.proj4.empty() && g.proj4.back() == ' ') g.proj4.pop_back();
  OGRErr err = OGRERR_NONE;
  g.semi_major = srs.GetSemiMajor(&err);
  g.inverse_flattening = srs.GetInvFlattening(&err);
  return g;
}

void write_ugrid(const char* path, const UgridMesh& m) {
  const auto n_nodes = m.node_x.size(), n_faces = m.face_nodes.size() / 4,
             n_edges = m.edge_nodes.size() / 2, n_boundary = m.boundary_nodes.size() / 2;
  const GridMapping crs = grid_mapping(m.crs);
  int f = -1;
  // NC_64BIT_OFFSET: no HDF5 object times, so the same mesh gives the same bytes.
  nc(nc_create(path, NC_CLOBBER | NC_64BIT_OFFSET, &f), "cannot create the file");
  struct Closer {
    int f;
    ~Closer() {
      if (f >= 0) nc_close(f);
    }
  } closer{f};
  nc(nc_set_fill(f, NC_NOFILL, nullptr), "nc_set_fill");
  int d_node, d_face, d_edge, d_max, d_two, d_bnd = -1;
  nc(nc_def_dim(f, "mesh2d_nNodes", n_nodes, &d_node), "mesh2d_nNodes");
  nc(nc_def_dim(f, "mesh2d_nEdges", n_edges, &d_edge), "mesh2d_nEdges");
  nc(nc_def_dim(f, "mesh2d_nFaces", n_faces, &d_face), "mesh2d_nFaces");
  nc(nc_def_dim(f, "mesh2d_nMax_face_nodes", 4, &d_max), "mesh2d_nMax_face_nodes");
  nc(nc_def_dim(f, "Two", 2, &d_two), "Two");
  if (n_boundary) nc(nc_def_dim(f, "mesh2d_nBoundary_edges", n_boundary, &d_bnd), "boundary");

  const std::string mapping = crs.geographic ? "wgs84" : "projected_coordinate_system";
  int v_crs = -1;
  if (crs.known) {
    nc(nc_def_var(f, mapping.c_str(), NC_INT, 0, nullptr, &v_crs), "grid mapping");
    text_attribute(f, v_crs, "name", crs.name);
    if (crs.epsg) {
      int_attribute(f, v_crs, "epsg", crs.epsg);
      text_attribute(f, v_crs, "EPSG_code", fmt::format("EPSG:{}", crs.epsg));
    }
    text_attribute(f, v_crs, "grid_mapping_name",
                   crs.geographic ? "latitude_longitude" : "Unknown projected");
    double_attribute(f, v_crs, "longitude_of_prime_meridian", 0.0);
    double_attribute(f, v_crs, "semi_major_axis", crs.semi_major);
    double_attribute(f, v_crs, "inverse_flattening", crs.inverse_flattening);
    text_attribute(f, v_crs, "crs_wkt", crs.wkt);
    text_attribute(f, v_crs, "proj4_params", crs.proj4);
  }

  int v_mesh;
  nc(nc_def_var(f, "mesh2d", NC_INT, 0, nullptr, &v_mesh), "mesh2d");
  text_attributes(f, v_mesh,
                  {{"cf_role", "mesh_topology"},
                   {"long_name", "Topology data of 2D mesh"},
                   {"node_coordinates", "mesh2d_node_x mesh2d_node_y"},
                   {"node_dimension", "mesh2d_nNodes"},
                   {"max_face_nodes_dimension", "mesh2d_nMax_face_nodes"},
                   {"edge_node_connectivity", "mesh2d_edge_nodes"},
                   {"edge_dimension", "mesh2d_nEdges"},
                   {"face_node_connectivity", "mesh2d_face_nodes"},
                   {"face_dimension", "mesh2d_nFaces"},
                   {"face_coordinates", "mesh2d_face_x mesh2d_face_y"}});
  int_attribute(f, v_mesh, "topology_dimension", 2);
  if (n_boundary) text_attribute(f, v_mesh, "boundary_node_connectivity", "mesh2d_boundary_nodes");

  const auto coordinate = [&](const char* name, int dim, const char* location, bool is_x,
                              const char* long_name) {
    int v;
    nc(nc_def_var(f, name, NC_DOUBLE, 1, &dim, &v), name);
    if (crs.geographic) {
      text_attribute(f, v, "standard_name", is_x ? "longitude" : "latitude");
      text_attribute(f, v, "units", is_x ? "degrees_east" : "degrees_north");
    } else if (crs.known) {
      text_attribute(f, v, "standard_name",
                     is_x ? "projection_x_coordinate" : "projection_y_coordinate");
      text_attribute(f, v, "units", "m");
    }
    text_attribute(f, v, "long_name", long_name);
    text_attribute(f, v, "mesh", "mesh2d");
    text_attribute(f, v, "location", location);
    return v;
  };
  const int v_nx = coordinate("mesh2d_node_x", d_node, "node", true, "x-coordinate of mesh nodes");
  const int v_ny = coordinate("mesh2d_node_y", d_node, "node", false, "y-coordinate of mesh nodes");
  const int v_fx = coordinate("mesh2d_face_x", d_face, "face", true, "x-coordinate of face centroids");
  const int v_fy = coordinate("mesh2d_face_y", d_face, "face", false, "y-coordinate of face centroids");

  int v_nz;
  nc(nc_def_var(f, "mesh2d_node_z", NC_DOUBLE, 1, &d_node, &v_nz), "mesh2d_node_z");
  text_attributes(f, v_nz,
                  {{"standard_name", "altitude"},
                   {"long_name", "bed level at the mesh nodes (minus the node depth)"},
                   {"units", "m"},
                   {"positive", "up"},
                   {"mesh", "mesh2d"},
                   {"location", "node"},
                   {"coordinates", "mesh2d_node_x mesh2d_node_y"}});
  if (crs.known) text_attribute(f, v_nz, "grid_mapping", mapping);

  const auto connectivity = [&](const char* name, int d0, int d1, const char* role,
                                const char* long_name) {
    int v;
    const int dims[2] = {d0, d1};
    nc(nc_def_var(f, name, NC_INT, 2, dims, &v), name);
    text_attribute(f, v, "cf_role", role);
    text_attribute(f, v, "mesh", "mesh2d");
    text_attribute(f, v, "long_name", long_name);
    int_attribute(f, v, "start_index", 1);
    int_attribute(f, v, "_FillValue", -999);
    return v;
  };
  const int v_faces = connectivity("mesh2d_face_nodes", d_face, d_max, "face_node_connectivity",
                                   "Vertex nodes of mesh faces (counterclockwise)");
  text_attribute(f, v_faces, "location", "face");
  const int v_edges = connectivity("mesh2d_edge_nodes", d_edge, d_two, "edge_node_connectivity",
                                   "Start and end nodes of mesh edges");
  text_attribute(f, v_edges, "location", "edge");
  int v_bnd = -1, v_btype = -1, v_bseg = -1;
  if (n_boundary) {
    v_bnd = connectivity("mesh2d_boundary_nodes", d_bnd, d_two, "boundary_node_connectivity",
                         "Start and end nodes of boundary edges, segment by segment, domain "
                         "on the left");
    nc(nc_def_var(f, "mesh2d_boundary_type", NC_BYTE, 1, &d_bnd, &v_btype), "boundary type");
    text_attribute(f, v_btype, "long_name", "boundary type of each boundary edge");
    text_attribute(f, v_btype, "mesh", "mesh2d");
    text_attribute(f, v_btype, "location", "boundary");
    const signed char flags[3] = {0, 1, 2};
    nc(nc_put_att_schar(f, v_btype, "flag_values", NC_BYTE, 3, flags), "flag_values");
    text_attribute(f, v_btype, "flag_meanings", "mainland island open");
    nc(nc_def_var(f, "mesh2d_boundary_segment", NC_INT, 1, &d_bnd, &v_bseg), "boundary segment");
    text_attribute(f, v_bseg, "long_name",
                   "boundary segment of each boundary edge (from 1: open segments first, then "
                   "land ones, as in hgrid.gr3)");
    text_attribute(f, v_bseg, "mesh", "mesh2d");
    text_attribute(f, v_bseg, "location", "boundary");
  }

  text_attribute(f, NC_GLOBAL, "Conventions", "CF-1.8 UGRID-1.0");
  text_attribute(f, NC_GLOBAL, "title", "quadrilateral mesh");
  text_attribute(f, NC_GLOBAL, "source", m.source);
  nc(nc_enddef(f), "nc_enddef");

  if (crs.known) {
    const int zero = 0;
    nc(nc_put_var_int(f, v_crs, crs.epsg ? &crs.epsg : &zero), "grid mapping value");
  }
  const int mesh_value = 0;
  nc(nc_put_var_int(f, v_mesh, &mesh_value), "mesh2d value");
  nc(nc_put_var_double(f, v_nx, m.node_x.data()), "mesh2d_node_x");
  nc(nc_put_var_double(f, v_ny, m.node_y.data()), "mesh2d_node_y");
  nc(nc_put_var_double(f, v_nz, m.node_z.data()), "mesh2d_node_z");
  nc(nc_put_var_double(f, v_fx, m.face_x.data()), "mesh2d_face_x");
  nc(nc_put_var_double(f, v_fy, m.face_y.data()), "mesh2d_face_y");
  // Ids 1-based in the file (start_index 1).
  const auto put_ids = [&](int v, const std::vector<std::int32_t>& ids, const char* name) {
    std::vector<int> one(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) one[i] = ids[i] + 1;
    nc(nc_put_var_int(f, v, one.data()), name);
  };
  put_ids(v_faces, m.face_nodes, "mesh2d_face_nodes");
  put_ids(v_edges, m.edge_nodes, "mesh2d_edge_nodes");
  if (n_boundary) {
    put_ids(v_bnd, m.boundary_nodes, "mesh2d_boundary_nodes");
    nc(nc_put_var_schar(f, v_btype, reinterpret_cast<const signed char*>(m.boundary_type.data())),
       "mesh2d_boundary_type");
    nc(nc_put_var_int(f, v_bseg, m.boundary_segment.data()), "mesh2d_boundary_segment");
  }
  closer.f = -1;
  nc(nc_close(f), "cannot finish the file");
}

}  // namespace

}  // namespace paraquad::ogr_module

extern "C" __attribute__((visibility("default"))) void paraquad_ugrid_write_v1(
    const char* path, const paraquad::ogr_module::UgridMesh* mesh, std::string* error) {
  try {
    paraquad::ogr_module::write_ugrid(path, *mesh);
  } catch (const std::exception& e) {
    *error = e.what();
  }
}
