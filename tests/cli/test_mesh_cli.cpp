// paraquad mesh --method none end to end: a valid mesh that Gmsh, meshio and the
// independent checker read with the figures of the report.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;
const std::string kTests = PARAQUAD_TESTS_ROOT;

TEST(MeshCli, PipeRoundTripsThroughGmshMeshioAndTheChecker) {
  TempDir dir;
  const auto msh = (dir / "pipe.msh").string();
  const auto region = (dir / "pipe.poly").string();
  ASSERT_EQ(run(kBinary + " info builtin:pipe:2000 -o '" + region + "'").status, 0);
  const auto r = run(kBinary + " mesh '" + region + "' -o '" + msh + "' --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  const auto& m = report["mesh"];
  EXPECT_TRUE(m["valid"].get<bool>());
  EXPECT_EQ(m["n_non_quads"], 0);
  EXPECT_EQ(m["inverted"], 0);
  EXPECT_GT(m["sj_min"].get<double>(), 0.0);
  EXPECT_GT(m["sj_mean"].get<double>(), 0.9);
  for (const char* key : {"read", "mesh", "write", "total"})
    EXPECT_TRUE(report["timing_s"].contains(key));
  EXPECT_TRUE(m.contains("fallback_fronts"));

  // The independent checker, against the region: valid, the same figures.
  const auto c = run(std::string(PARAQUAD_PYTHON) + " '" + kTests + "/tools/check.py' mesh '" +
                     msh + "' --region '" + region + "'");
  ASSERT_EQ(c.status, 0) << c.out << c.err;
  const auto chk = nlohmann::json::parse(c.out);
  for (const char* key :
       {"n_vertices", "n_quads", "inverted", "singularities", "singularities_boundary"})
    EXPECT_EQ(chk[key], m[key]) << key;
  for (const char* key : {"sj_mean", "sj_std", "sj_min"})
    EXPECT_NEAR(chk[key].get<double>(), m[key].get<double>(), 1e-12) << key;

  // Gmsh loads and re-saves it; our reader finds the same mesh in Gmsh's file.
  const auto resaved = (dir / "resaved.msh").string();
  ASSERT_EQ(
      run(std::string(GMSH_EXECUTABLE) + " '" + msh + "' -save -format msh41 -o '" + resaved + "'")
          .status,
      0);
  const auto q = run(kBinary + " quality '" + resaved + "' --report -");
  ASSERT_EQ(q.status, 0) << q.err;
  const auto back = nlohmann::json::parse(q.out)["mesh"];
  EXPECT_EQ(back["n_quads"], m["n_quads"]);
  EXPECT_EQ(back["n_vertices"], m["n_vertices"]);
  EXPECT_NEAR(back["sj_min"].get<double>(), m["sj_min"].get<double>(), 1e-9);

  // meshio reads the same counts.
  const auto mio =
      run(std::string(PARAQUAD_PYTHON) + " -c \"import meshio; m = meshio.read('" + msh +
          "'); print(len(m.points), sum(len(c.data) for c in m.cells if c.type == 'quad'))\"");
  ASSERT_EQ(mio.status, 0) << mio.err;
  // (meshio 5.0 prints a blank line before its own output.)
  const std::string expected = std::to_string(m["n_vertices"].get<long>()) + " " +
                               std::to_string(m["n_quads"].get<long>()) + "\n";
  EXPECT_TRUE(mio.out.ends_with(expected)) << mio.out;
}

// The CLI starts again with glibc's huge-page tunable where the kernel gives huge pages on
// request (app/huge_pages.hpp): the report says so, PARAQUAD_HUGE_PAGES=0 turns it off,
// and the mesh is the same bytes either way.
TEST(MeshCli, HugePagesOnOrOffSameBytes) {
  TempDir dir;
  const auto with = (dir / "with.msh").string(), without = (dir / "without.msh").string();
  const auto on = run("env -u GLIBC_TUNABLES -u PARAQUAD_HUGE_PAGES " + kBinary +
                      " mesh builtin:key:400 --method none -o '" + with + "' --report -");
  ASSERT_EQ(on.status, 0) << on.err;
  const auto off = run("env -u GLIBC_TUNABLES PARAQUAD_HUGE_PAGES=0 " + kBinary +
                       " mesh builtin:key:400 --method none -o '" + without + "' --report -");
  ASSERT_EQ(off.status, 0) << off.err;
  std::ifstream mode_file("/sys/kernel/mm/transparent_hugepage/enabled");
  const std::string mode((std::istreambuf_iterator<char>(mode_file)),
                         std::istreambuf_iterator<char>());
  const bool expected = mode.find("[madvise]") != std::string::npos;
  EXPECT_EQ(nlohmann::json::parse(on.out)["params"]["huge_pages"].get<bool>(), expected) << mode;
  EXPECT_FALSE(nlohmann::json::parse(off.out)["params"]["huge_pages"].get<bool>());
  std::ifstream a(with, std::ios::binary), b(without, std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string bytes_b((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(bytes_a.empty());
  EXPECT_EQ(bytes_a, bytes_b);
}

TEST(MeshCli, VtuAndMsh22AndBinaryOutputs) {
  TempDir dir;
  for (const std::string& args :
       {std::string("-o '") + (dir / "k.vtu").string() + "'",
        std::string("-o '") + (dir / "k22.msh").string() + "' --msh-version 2.2",
        std::string("-o '") + (dir / "kb.msh").string() + "' --binary"}) {
    const auto r = run(kBinary + " mesh builtin:key:600 " + args);
    EXPECT_EQ(r.status, 0) << args << r.err;
  }
  EXPECT_NE(slurp(dir / "k.vtu").find("<VTKFile"), std::string::npos);
  EXPECT_EQ(slurp(dir / "k22.msh").substr(0, 20), "$MeshFormat\n2.2 0 8\n");
  EXPECT_EQ(slurp(dir / "kb.msh").substr(0, 20), "$MeshFormat\n4.1 1 8\n");
  for (const char* f : {"k22.msh", "kb.msh"})
    EXPECT_EQ(run(kBinary + " quality '" + (dir / f).string() + "'").status, 0) << f;
}

TEST(MeshCli, PictureOfTheMeshPngAndSvg) {
  // mesh --picture (issue 3, item 5): the mesh's quads coloured by SJ, beside the mesh.
  TempDir dir;
  const auto png = dir / "k.png", svg = dir / "k.svg", msh = dir / "k.msh";
  auto r = run(kBinary + " mesh builtin:key:400 --method none -o '" + msh.string() +
               "' --picture '" + png.string() + "' --picture-size 300");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
  EXPECT_TRUE(std::filesystem::exists(msh));
  r = run(kBinary + " mesh builtin:key:400 --method none --picture '" + svg.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
}

TEST(MeshCli, BadPictureExtensionLeftTheMeshBehind) {
  // The bug: `mesh -o k.msh --picture k.bmp` meshed, wrote k.msh and its report, then
  // refused the picture with exit status 2, leaving those files behind. Now every command
  // checks --picture before any work: exit 2, the file named, nothing written.
  TempDir dir;
  const auto bad = dir / "k.bmp", msh = dir / "k.msh", report = dir / "k.json",
             region = dir / "k.geojson";
  auto r = run(kBinary + " mesh builtin:key:400 --method none -o '" + msh.string() +
               "' --report '" + report.string() + "' --picture '" + bad.string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
  r = run(kBinary + " info builtin:key:400 -o '" + region.string() + "' --picture '" +
          bad.string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  for (const auto& f : {bad, msh, report, region}) EXPECT_FALSE(std::filesystem::exists(f)) << f;
}

TEST(MeshCli, BadOutputExtensionLeavesNothing) {
  TempDir dir;
  const auto r = run(kBinary + " mesh builtin:key:200 -o '" + (dir / "k.stl").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "k.stl"));
}

}  // namespace
}  // namespace paraquad::test

namespace paraquad::test {
namespace {

TEST(MeshCliSplit, OnePartFilePerPartAndAPvtuIndex) {
  TempDir dir;
  const auto out = dir / "m.vtu";
  const auto r = run(std::string(PARAQUAD_BINARY) + " mesh builtin:key:1500 -k 4 --cells 600 -o '" +
                     out.string() + "' --split");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto index = slurp(dir / "m.pvtu");
  for (int p = 1; p <= 4; ++p) {
    EXPECT_TRUE(std::filesystem::exists(dir / ("m_" + std::to_string(p) + ".vtu"))) << p;
    EXPECT_NE(index.find("m_" + std::to_string(p) + ".vtu"), std::string::npos) << index;
  }
  // meshio reads every piece; the pieces' quads add up to the whole mesh's.
  const auto count =
      run(std::string(PARAQUAD_PYTHON) +
          " -c \"import meshio,sys; d=sys.argv[1]; "
          "print(sum(sum(len(c.data) for c in meshio.read(f'{d}/m_{i}.vtu').cells) "
          "for i in range(1,5)), sum(len(c.data) for c in meshio.read(f'{d}/m.vtu').cells))\" '" +
          dir.path().string() + "'");
  ASSERT_EQ(count.status, 0) << count.err;
  std::istringstream in(count.out);
  long parts = 0, whole = -1;
  in >> parts >> whole;
  EXPECT_EQ(parts, whole);
  EXPECT_GT(whole, 1000);
}

}  // namespace
}  // namespace paraquad::test

namespace paraquad::test {
namespace {

// The report's fidelity block against the independent checker's own figures (SPEC §2
// "Fidelity"): a partitioned, resampled pipe, every boundary vertex on the input.
TEST(MeshCli, FidelityBlockAgreesWithTheChecker) {
  TempDir dir;
  const auto msh = (dir / "pipe.msh").string();
  const auto region = (dir / "pipe.geojson").string();
  ASSERT_EQ(run(kBinary + " info builtin:pipe:1000 -o '" + region + "'").status, 0);
  const auto r =
      run(kBinary + " mesh '" + region + "' --size 40 --resample -k 8 -o '" + msh + "' --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto f = nlohmann::json::parse(r.out)["fidelity"];
  EXPECT_EQ(f["boundary_vertices_off_input"], 0);
  EXPECT_EQ(f["features_closed_count"], 0);
  EXPECT_EQ(f["rings_dropped_count"], 0);
  const auto c = run(std::string(PARAQUAD_PYTHON) + " '" + kTests + "/tools/check.py' mesh '" +
                     msh + "' --region '" + region + "' --area-rtol 1e-3 --size 40");
  ASSERT_EQ(c.status, 0) << c.out << c.err;
  const auto chk = nlohmann::json::parse(c.out)["fidelity"];
  EXPECT_EQ(chk["boundary_vertices_off_input"], 0);
  EXPECT_EQ(chk["boundary_vertices"], f["boundary_vertices"]);
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::abs(b); };
  EXPECT_GT(f["hausdorff"]["max"].get<double>(), 0.0);
  for (const char* key : {"max", "mesh_to_input", "input_to_mesh"}) {
    const char* theirs = std::string(key) == "max" ? "hausdorff" : key;
    EXPECT_TRUE(same(chk[theirs].get<double>(), f["hausdorff"][key].get<double>()))
        << key << ": checker " << chk[theirs] << ", report " << f["hausdorff"][key];
  }
  for (const char* key : {"area_input", "area_mesh", "area_relative_difference"})
    EXPECT_TRUE(same(chk[key].get<double>(), f[key].get<double>()))
        << key << ": checker " << chk[key] << ", report " << f[key];
}

// The comb (200 slots 0.1 wide, 20 deep) at the default h: meshed, with a note
// naming the closed slots; --keep-features refuses it, naming one.
TEST(MeshCli, ClosedFeaturesAreNotedOrRefused) {
  TempDir dir;
  const auto region = (dir / "comb.poly").string();
  {
    // A Triangle .poly (model units): the band's corners and every slot's four corners.
    std::vector<std::pair<double, double>> pts{{0, 0}, {200, 0}, {200, 10}};
    for (int i = 199; i >= 0; --i) {
      const double x = i + 0.5;
      for (const auto& p : {std::pair{x + 0.05, 10.0}, std::pair{x + 0.05, 30.0},
                            std::pair{x - 0.05, 30.0}, std::pair{x - 0.05, 10.0}})
        pts.push_back(p);
    }
    pts.push_back({0, 10});
    std::ofstream out(region);
    out.precision(17);
    out << pts.size() << " 2 0 0\n";
    for (std::size_t i = 0; i < pts.size(); ++i)
      out << i + 1 << " " << pts[i].first << " " << pts[i].second << "\n";
    out << pts.size() << " 0\n";
    for (std::size_t i = 0; i < pts.size(); ++i)
      out << i + 1 << " " << i + 1 << " " << (i + 1) % pts.size() + 1 << "\n";
    out << "0\n";
  }
  const auto r = run(kBinary + " mesh '" + region + "' --method none --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("features narrower than the boundary spacing closed"), std::string::npos)
      << r.err;
  const auto report = nlohmann::json::parse(r.out);
  const auto& f = report["fidelity"];
  EXPECT_GE(f["features_closed_count"].get<int>(), 190);
  EXPECT_LE(f["features_closed"].size(), 100u);
  EXPECT_NEAR(f["area_input"].get<double>(), 2400.0, 1e-6);
  EXPECT_NEAR(f["area_difference"].get<double>(), -88.6, 1.0);
  EXPECT_NEAR(f["features_closed"][0]["width"].get<double>(), 0.1, 0.01);
  EXPECT_FALSE(report["notes"].empty());

  const auto k = run(kBinary + " mesh '" + region + "' --method none --keep-features -o '" +
                     (dir / "comb.msh").string() + "'");
  EXPECT_EQ(k.status, 2) << k.err;
  EXPECT_NE(k.err.find(" wide, narrower than the boundary spacing h = 10.5"), std::string::npos)
      << k.err;
  EXPECT_NE(k.err.find("would be closed (--keep-features)"), std::string::npos) << k.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "comb.msh"));
  // Partitioned, the same refusal before any meshing.
  const auto kp = run(kBinary + " mesh '" + region + "' -k 4 --keep-features");
  EXPECT_EQ(kp.status, 2) << kp.err;
}


// --open-boundary LINES marks the boundary along the lines open: on the channel, the east
// side drawn as a line (past its ends) gives the .gr3 of --open-marker 2, byte for byte.
TEST(MeshCli, OpenBoundaryLinesGiveTheOpenMarkersGrid) {
  TempDir dir;
  const std::filesystem::path channel = kTests + "/io/data/open_channel.poly";
  const auto marker = dir / "marker.gr3", lines = dir / "lines.gr3";
  ASSERT_EQ(run(kBinary + " mesh " + quoted(channel) + " --size 10 -k 4 --open-marker 2 -o " +
                quoted(marker))
                .status,
            0);
  const auto r = run(kBinary + " mesh " + quoted(channel) + " --size 10 -k 4 --open-boundary " +
                     quoted(std::filesystem::path(kTests + "/io/data/open_channel_east.geojson")) + " -o " +
                     quoted(lines) + " --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(slurp(lines) == slurp(marker));
  const auto out = nlohmann::json::parse(r.out)["output"];
  EXPECT_EQ(out["open_boundary"]["region_segments"], 1);
  EXPECT_EQ(out["open_boundary"]["length"], 100.0);
  EXPECT_EQ(out["open_boundary"]["tag"], 3);  // the region uses 1 and 2
  EXPECT_EQ(out["boundary"]["open_segments"], 1);
  // --open-attribute: of three sides drawn, only the one marked open=1 (west has open=0,
  // south no value): the same grid again; an attribute the file lacks is an error.
  const std::filesystem::path sides = kTests + "/io/data/open_channel_sides.geojson";
  const auto attributed = dir / "attributed.gr3";
  ASSERT_EQ(run(kBinary + " mesh " + quoted(channel) + " --size 10 -k 4 --open-boundary " +
                quoted(sides) + " --open-attribute open -o " + quoted(attributed))
                .status,
            0);
  EXPECT_TRUE(slurp(attributed) == slurp(marker));
  const auto lacking = run(kBinary + " mesh " + quoted(channel) + " --size 10 -k 4 --open-boundary " +
                           quoted(sides) + " --open-attribute kind -o " + quoted(dir / "x.gr3"));
  EXPECT_EQ(lacking.status, 2);
  EXPECT_NE(lacking.err.find("the features have no attribute 'kind'"), std::string::npos)
      << lacking.err;
  // Lines nowhere near the boundary: exit 2 naming the file, no mesh file.
  const auto far = run(kBinary + " mesh builtin:key --open-boundary " +
                       quoted(std::filesystem::path(kTests + "/io/data/open_channel_east.geojson")) + " -o " +
                       quoted(dir / "far.gr3"));
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.err.find("open_channel_east.geojson: no boundary segment of builtin:key lies"),
            std::string::npos)
      << far.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "far.gr3"));
}

// Regression (separator end lost its tag): a separator ending inside a boundary segment
// started a stretch tagged 1 whatever the segment's tag, so an open side crossed by
// separators came out as several open segments with land between them. The bay's south
// side, given in lon/lat (transformed to EPSG:6372), stays one open segment at every k.
TEST(MeshCli, OpenSideCrossedBySeparatorsStaysOneSegment) {
  TempDir dir;
  for (const std::string k : {"--method none", "-k 4", "-k 16"}) {
    const auto r = run(kBinary + " mesh " + quoted(std::filesystem::path(kTests + "/io/data/bay_epsg6372.geojson")) +
                       " --size 400 " + k + " --open-boundary " +
                       quoted(std::filesystem::path(kTests + "/io/data/bay_south_lonlat.geojson")) +
                       " --open-tolerance 1 -o " + quoted(dir / "bay.gr3") + " --report -");
    ASSERT_EQ(r.status, 0) << k << r.err;
    const auto out = nlohmann::json::parse(r.out)["output"];
    EXPECT_EQ(out["boundary"]["open_segments"], 1) << k;
    EXPECT_EQ(out["boundary"]["mainland_segments"], 1) << k;
    EXPECT_GE(out["boundary"]["open_edges"].get<int>(), 50) << k;  // 20 km at 400 m
    EXPECT_EQ(out["open_boundary"]["length"], 20000.0) << k;
  }
}


// Issue 24: every stage's CPU seconds (every thread) beside its wall seconds.
TEST(MeshCli, ReportsCpuSecondsBesideWallSecondsPerStage) {
  for (const char* method : {"none", "cvt-gp"}) {
    const auto r = run(kBinary + " mesh builtin:key:400 --method " + method +
                       " -k 4 --threads 2 --report -");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto report = nlohmann::json::parse(r.out);
    const auto& wall = report["timing_s"];
    const auto& cpu = report["cpu_s"];
    ASSERT_TRUE(cpu.is_object()) << method;
    for (const auto& [stage, seconds] : wall.items()) {
      ASSERT_TRUE(cpu.contains(stage)) << method << " " << stage;
      EXPECT_GE(cpu[stage].get<double>(), 0.0) << method << " " << stage;
    }
    EXPECT_EQ(cpu.size(), wall.size()) << method;
    // The whole run: some CPU, at most two threads' worth (and a little for the runtime).
    const double w = wall["total"].get<double>(), c = cpu["total"].get<double>();
    EXPECT_GT(c, 0.2 * w) << method;
    EXPECT_LT(c, 2.0 * w + 0.05) << method;
    if (std::string(method) != "none") {
      const auto& rank = report["pipeline"]["per_rank"][0];
      EXPECT_DOUBLE_EQ(rank["mesh_cpu_s"].get<double>(), cpu["mesh"].get<double>());
      EXPECT_DOUBLE_EQ(rank["relax_cpu_s"].get<double>(), cpu["relax"].get<double>());
    }
  }
}

}  // namespace
}  // namespace paraquad::test
