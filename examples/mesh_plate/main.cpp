// mesh_plate: a 100 × 60 plate with a bolt hole, meshed into quads by the installed
// library, with its figures printed and the mesh written to the file given (or plate.msh).
#include <cmath>
#include <cstdio>
#include <paraquad/paraquad.hpp>

int main(int argc, char** argv) {
  // The outer ring, then the hole: a 32-gon of radius 10 around (50, 30).
  paraquad::Ring plate{{0, 0}, {100, 0}, {100, 60}, {0, 60}}, hole;
  for (int i = 0; i < 32; ++i) {
    const double a = 2 * M_PI * i / 32;
    hole.push_back({50 + 10 * std::cos(a), 30 + 10 * std::sin(a)});
  }
  try {
    const paraquad::Region region = paraquad::region_from_rings({plate, hole}, "plate");
    paraquad::MeshOptions options;
    options.size = 2;
    options.k = 4;
    const paraquad::Mesh mesh = paraquad::mesh(region, options);
    const paraquad::Quality q =
        paraquad::quality(mesh.points(), mesh.n_points(), mesh.quads(), mesh.n_quads());
    std::printf("paraquad %s: %lld points, %lld quads, valid %s, SJ min %.3f\n",
                paraquad::version(), static_cast<long long>(mesh.n_points()),
                static_cast<long long>(mesh.n_quads()), q.valid ? "yes" : "no", q.sj_min);
    mesh.write(argc > 1 ? argv[1] : "plate.msh");
    return q.valid ? 0 : 1;
  } catch (const paraquad::InvalidRegion& e) {
    std::fprintf(stderr, "invalid region: %s\n", e.what());
    return 2;
  } catch (const paraquad::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  }
}
