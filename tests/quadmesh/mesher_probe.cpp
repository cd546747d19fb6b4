// mesher_probe FILE.poly|FILE.rings SIZE [prepared]: meshes a Triangle .poly (or test .rings)
// region with the quad mesher and prints time, quads and SJ figures. With "prepared" the boundary
// is meshed as given (mesh_prepared_region, as the parallel pipeline does), otherwise it goes
// through prepare_boundary first (paraquad mesh --method none). With PARAQUAD_PROBE_BAD=S it also
// lists every quad below SJ S (its corners on the boundary, its worst corner and the prepared
// boundary angle there) and every prepared corner sharper than asin(S). A development tool.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string_view>
#include <vector>

#include "core/context.hpp"
#include "core/error.hpp"
#include "poly_reader.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

int main(int argc, char** argv) {
  using namespace paraquad;
  if (argc < 3) {
    std::cerr << "usage: mesher_probe FILE.poly SIZE [prepared]\n";
    return 2;
  }
  try {
    const std::string file = argv[1];
    Region region = file.rfind("builtin:", 0) == 0 ? make_builtin(file)
                    : file.size() > 6 && file.substr(file.size() - 6) == ".rings"
                        ? testing::read_rings_file(file)
                        : testing::read_poly_file(file);
    validate_region(region, Context{});
    MeshOptions options;
    options.size = std::atof(argv[2]);
    const bool as_given = argc > 3 && std::string(argv[3]) == "prepared";
    const auto t0 = std::chrono::steady_clock::now();
    MeshStats stats;
    const Region prepared = as_given ? region : prepare_boundary(region, options, stats).region;
    const auto t1 = std::chrono::steady_clock::now();
    Context ctx;
    ctx.log = [&](std::string_view note) {
      std::cerr << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                << " s: " << note << "\n";
    };
    ctx.progress = [&](std::string_view stage, double) {
      std::cerr << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                << " s: " << stage << "\n";
    };
    const QuadMesh mesh =
        mesh_prepared_region(prepared, settle_sizing(region, options.size), options, ctx, stats);
    const auto t2 = std::chrono::steady_clock::now();
    const auto q = assess_quality(mesh, &prepared, 1e-6);
    std::cout << argv[1] << ": input " << region.n_points() << " points, prepared "
              << prepared.n_points() << "; prepare "
              << std::chrono::duration<double>(t1 - t0).count() << " s, mesh "
              << std::chrono::duration<double>(t2 - t1).count() << " s; " << mesh.n_quads()
              << " quads, SJ mean " << q.sj_mean << " min " << q.sj_min << ", singular "
              << q.singularities << ", valid " << q.valid << ", refinements " << stats.refinements
              << ", leftovers " << stats.leftover_triangles << ", interior points "
              << stats.interior_points << "\n";
    std::cout << "  times: points " << stats.t_points << " s, triangulation " << stats.t_triangulate
              << " s, pairing " << stats.t_pair << " s, closure " << stats.t_close
              << " s, smoothing " << stats.t_smooth << " s; fallback fronts "
              << stats.fallback_fronts << "\n";
    for (const auto& p : q.problems) std::cout << "  problem: " << p << "\n";
    if (const char* bad = std::getenv("PARAQUAD_PROBE_BAD")) {
      const double below = std::atof(bad);
      // The interior angle (degrees) of the prepared boundary at every prepared point.
      std::vector<double> angle(prepared.points.size(), 180.0);
      for (std::int64_t r = 0; r < prepared.n_rings(); ++r) {
        const auto b = prepared.ring_start[r], e = prepared.ring_start[r + 1];
        for (auto i = b; i < e; ++i) {
          const Point p = prepared.points[i];
          const Point u = prepared.points[prepared.next_in_ring(r, i)] - p;
          const Point w = prepared.points[i == b ? e - 1 : i - 1] - p;
          double a = std::atan2(cross(u, w), dot(u, w)) * 180.0 / 3.14159265358979;
          if (a < 0) a += 360.0;
          angle[i] = a;
          if (std::sin(a * 3.14159265358979 / 180.0) < below && a < 90)
            std::cout << std::setprecision(10) << "  sharp corner: ring " << r << " point " << i
                      << " (" << p.x << ", " << p.y << ") angle " << a << " source "
                      << prepared.vertex_source[i] << "\n";
        }
      }
      const auto sj = scaled_jacobians(mesh);
      const auto nb = static_cast<std::int64_t>(prepared.points.size());
      for (std::size_t k = 0; k < sj.size(); ++k) {
        if (!(sj[k] < below)) continue;
        const auto& v = mesh.quads[k];
        int on_boundary = 0, worst = 0;
        double worst_sj = 2;
        for (int c = 0; c < 4; ++c) {
          on_boundary += v[c] < nb;
          const Point p = mesh.coords[v[c]], u = mesh.coords[v[(c + 1) % 4]] - p,
                      w = mesh.coords[v[(c + 3) % 4]] - p;
          const double s = cross(u, w) / (norm(u) * norm(w));
          if (s < worst_sj) worst_sj = s, worst = c;
        }
        const auto wv = v[worst];
        std::cout << std::setprecision(6) << "  bad quad " << k << " SJ " << sj[k] << ": "
                  << on_boundary << " boundary corners, worst corner vertex " << wv
                  << (wv < nb ? " (boundary, prepared angle " + std::to_string(angle[wv]) + ")"
                              : std::string(" (interior)"))
                  << std::setprecision(10) << " at (" << mesh.coords[wv].x << ", "
                  << mesh.coords[wv].y << ")\n";
      }
    }
    std::vector<int> used(mesh.coords.size(), 0);
    for (const auto& quad : mesh.quads)
      for (auto v : quad) used[v] = 1;
    for (std::size_t v = 0; v < used.size(); ++v)
      if (!used[v])
        std::cout << std::setprecision(17) << "  unused vertex " << v << " (" << mesh.coords[v].x
                  << ", " << mesh.coords[v].y << ")\n";
    return q.valid ? 0 : 1;
  } catch (const std::exception& e) {
    std::cout << argv[1] << ": " << e.what() << "\n";
    return 1;
  }
}
