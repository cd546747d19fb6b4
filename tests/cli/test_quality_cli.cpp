// paraquad quality against the independent checker (tests/tools/check.py) on Gmsh's own
// quad meshes, and its exit statuses.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;
const std::string kTests = PARAQUAD_TESTS_ROOT;

/// Meshes tests/cli/data/NAME.geo with Gmsh into `dir`, in the given format.
std::string gmsh_mesh(const TempDir& dir, const std::string& name, const std::string& format,
                      bool binary = false) {
  const auto out = (dir / (name + "-" + format + (binary ? "-bin" : "") + ".msh")).string();
  const auto r = run(std::string(GMSH_EXECUTABLE) + " '" + kTests + "/cli/data/" + name +
                     ".geo' -2 -format " + format + (binary ? " -bin" : "") + " -o '" + out + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  return out;
}

TEST(QualityCli, AgreesWithTheIndependentCheckerOnAGmshPlateWithAHole) {
  TempDir dir;
  for (const auto& [format, binary] :
       {std::pair{"msh41", false}, std::pair{"msh41", true}, std::pair{"msh22", false}}) {
    const auto mesh = gmsh_mesh(dir, "plate_with_hole", format, binary);
    const auto ours = run(kBinary + " quality '" + mesh + "' --report -");
    ASSERT_EQ(ours.status, 0) << ours.err;
    const auto checker =
        run(std::string(PARAQUAD_PYTHON) + " '" + kTests + "/tools/check.py' mesh '" + mesh + "'");
    ASSERT_EQ(checker.status, 0) << checker.out << checker.err;
    const auto m = nlohmann::json::parse(ours.out)["mesh"];
    const auto c = nlohmann::json::parse(checker.out);
    ASSERT_GT(m["n_quads"].get<int>(), 100) << format;
    for (const char* key : {"n_vertices", "n_quads", "n_non_quads", "inverted", "singularities",
                            "singularities_boundary", "n_boundary_edges", "n_boundary_loops"})
      EXPECT_EQ(m[key], c[key]) << format << (binary ? " binary " : " ") << key;
    for (const char* key : {"sj_mean", "sj_std", "sj_min", "mesh_area"})
      EXPECT_NEAR(m[key].get<double>(), c[key].get<double>(), 1e-12) << format << " " << key;
    EXPECT_TRUE(m["valid"].get<bool>());
  }
}

// A resampled boundary cuts chords across the input's curves: the mesh's vertices are on the
// input boundary, its area is not the input's to 1e-9. --area-rtol says how much is valid,
// as the independent checker's option of the same name.
TEST(QualityCli, AreaToleranceAcceptsAResampledBoundaryAsTheCheckerDoes) {
  TempDir dir;
  const auto mesh = (dir / "pipe.msh").string();
  ASSERT_EQ(run(kBinary + " mesh builtin:pipe:400 --method none --resample --size 120 -o '" +
                mesh + "'")
                .status,
            0);
  const auto strict = run(kBinary + " quality '" + mesh + "' --region builtin:pipe:400 --report -");
  EXPECT_EQ(strict.status, 2);
  const auto m = nlohmann::json::parse(strict.out)["mesh"];
  const double diff = m["area_rel_diff"].get<double>();
  EXPECT_GT(diff, 1e-9);
  EXPECT_LT(diff, 1e-2);
  EXPECT_EQ(m["boundary_vertices_off_region"].get<int>(), 0);
  const auto loose = run(kBinary + " quality '" + mesh +
                         "' --region builtin:pipe:400 --area-rtol 1e-2 --report -");
  EXPECT_EQ(loose.status, 0) << loose.err;
  EXPECT_TRUE(nlohmann::json::parse(loose.out)["mesh"]["valid"].get<bool>());
  // The checker: invalid at its default 1e-9, valid at 1e-2, the same area difference.
  const auto region = (dir / "pipe.poly").string();
  ASSERT_EQ(run(kBinary + " info builtin:pipe:400 -o '" + region + "'").status, 0);
  const std::string check =
      std::string(PARAQUAD_PYTHON) + " '" + kTests + "/tools/check.py' mesh '" + mesh +
      "' --region '" + region + "'";
  const auto c_strict = run(check);
  EXPECT_FALSE(nlohmann::json::parse(c_strict.out)["valid"].get<bool>()) << c_strict.out;
  const auto c_loose = run(check + " --area-rtol 1e-2");
  const auto c = nlohmann::json::parse(c_loose.out);
  EXPECT_TRUE(c["valid"].get<bool>()) << c_loose.out;
  EXPECT_NEAR(c["area_rel_diff"].get<double>(), diff, 1e-9);
}

TEST(QualityCli, InvalidMeshIsExitTwoWithTheReasonAndStillReported) {
  TempDir dir;
  // Two quads that do not share their middle vertices (MSH 2.2 by hand).
  const auto mesh = dir / "split.msh";
  write_text(mesh,
             "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n8\n1 0 0 0\n2 1 0 0\n3 1 1 0\n"
             "4 0 1 0\n5 1 0 0\n6 2 0 0\n7 2 1 0\n8 1 1 0\n$EndNodes\n$Elements\n2\n"
             "1 3 2 1 1 1 2 3 4\n2 3 2 1 1 5 6 7 8\n$EndElements\n");
  const auto report = dir / "r.json";
  const auto r =
      run(kBinary + " quality '" + mesh.string() + "' --report '" + report.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the mesh is not valid"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cross, touch or overlap"), std::string::npos) << r.err;
  const auto rep = nlohmann::json::parse(slurp(report));
  EXPECT_FALSE(rep["mesh"]["valid"].get<bool>());
  EXPECT_EQ(rep["mesh"]["n_quads"], 2);
}

TEST(QualityCli, PictureOfAGmshMesh) {
  TempDir dir;
  const auto mesh = gmsh_mesh(dir, "plate_with_hole", "msh41");
  const auto png = dir / "q.png";
  const auto r = run(kBinary + " quality '" + mesh + "' --picture '" + png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("valid                yes"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
}

TEST(QualityCli, MalformedMeshIsExitTwo) {
  TempDir dir;
  const auto mesh = dir / "bad.msh";
  write_text(mesh, "$MeshFormat\n9.9 0 8\n$EndMeshFormat\n");
  const auto r = run(kBinary + " quality '" + mesh.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(mesh.string()), std::string::npos) << r.err;
}

}  // namespace
}  // namespace paraquad::test
