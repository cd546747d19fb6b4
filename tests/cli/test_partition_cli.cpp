// paraquad partition: the report's figures against the independent checker
// (tests/tools/check.py partition) on the parts GeoJSON, for the direct CVT and for cvt-gp;
// the CVT block of the report; usage errors.
// GCC 12 warns falsely on chains of std::string operator+ (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;
const std::string kTests = PARAQUAD_TESTS_ROOT;
const std::string kData = PARAQUAD_DATA_DIR;

// Runs partition with `args` writing parts and report into `dir`, runs the checker on the
// parts, and compares every figure.
nlohmann::json partition_agrees_with_checker(const TempDir& dir, const std::string& input,
                                             const std::string& args) {
  const auto parts = (dir / "parts.geojson").string();
  const auto report = (dir / "r.json").string();
  const auto region = (dir / "region.geojson").string();
  const auto info = run(kBinary + " info " + input + " -o '" + region + "'");
  EXPECT_EQ(info.status, 0) << info.err;
  const auto r = run(kBinary + " partition " + input + " " + args + " -o '" + parts +
                     "' --report '" + report + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  const auto checker = run(std::string(PARAQUAD_PYTHON) + " '" + kTests +
                           "/tools/check.py' partition '" + parts + "' --region '" + region + "'");
  EXPECT_EQ(checker.status, 0) << checker.out << checker.err;
  const auto rep = nlohmann::json::parse(slurp(report));
  const auto c = nlohmann::json::parse(checker.out);
  const auto& p = rep["partition"];
  EXPECT_EQ(p["k"], c["k"]);
  EXPECT_EQ(p["N_C"], c["N_C"]);
  EXPECT_EQ(p["connected"], c["connected"]);
  for (const char* key : {"R_W", "R_C", "L_S"})
    EXPECT_NEAR(p[key].get<double>(), c[key].get<double>(), 1e-9 * std::fabs(c[key].get<double>()))
        << args << " " << key;
  // The checker takes θ = acos(cos θ), which loses half the digits near 0 and π (about
  // 1e-8 rad per nearly straight pair); ours uses atan2. Hence an absolute bound for δθ.
  for (const char* key : {"delta_theta", "delta_theta_std"})
    EXPECT_NEAR(p[key].get<double>(), c[key].get<double>(),
                1e-9 * std::fabs(c[key].get<double>()) + 1e-7)
        << args << " " << key;
  EXPECT_LT(c["area_rel_diff"].get<double>(), 1e-9);
  return rep;
}

TEST(PartitionCli, DirectCvtOfTheKeyAgreesWithTheChecker) {
  TempDir dir;
  const auto rep = partition_agrees_with_checker(dir, "builtin:key", "-k 32 --method cvt");
  EXPECT_GE(rep["partition"]["k"].get<int>(), 32);
  EXPECT_TRUE(rep["partition"]["connected"].get<bool>());
  const auto& cvt = rep["cvt"];
  EXPECT_EQ(cvt["cells"], 32);
  EXPECT_LT(cvt["energy_final"].get<double>(), cvt["energy_initial"].get<double>());
  EXPECT_GT(cvt["iterations"].get<int>(), 0);
  EXPECT_GE(rep["timing_s"]["cvt"].get<double>(), 0.0);
  EXPECT_EQ(rep["params"]["method"], "cvt");
}

TEST(PartitionCli, CvtGpOfThePipeAgreesWithTheCheckerAndIsConnected) {
  TempDir dir;
  const auto rep = partition_agrees_with_checker(dir, "builtin:pipe", "-k 16 --cells 2000");
  EXPECT_EQ(rep["partition"]["k"], 16);
  EXPECT_TRUE(rep["partition"]["connected"].get<bool>());
  EXPECT_EQ(rep["params"]["method"], "cvt-gp");
  // The pipe is round: axis-aligned squares fit it less well than the key (0.84).
  EXPECT_GE(rep["cvt"]["squareness"].get<double>(), 0.55);
}

TEST(PartitionCli, PictureIsAPng) {
  TempDir dir;
  const auto png = dir / "p.png";
  const auto r =
      run(kBinary + " partition builtin:key -k 8 --cells 500 --picture '" + png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
  EXPECT_NE(r.out.find("connected            yes"), std::string::npos) << r.out;
}

TEST(PartitionCli, MorePartsThanCellsIsExitTwo) {
  TempDir dir;
  const auto out = dir / "p.geojson";
  const auto r = run(kBinary + " partition builtin:key -k 50 --cells 20 -o '" + out.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("exceeds the number of CVT cells"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run(kBinary + " partition builtin:key --method nonsense").status, 2);
}

TEST(PartitionCli, OutputDoesNotDependOnTheThreadCount) {
  TempDir dir;
  std::string first;
  for (int threads : {1, 2, 3}) {
    const auto out = dir / ("p" + std::to_string(threads) + ".geojson");
    const auto r = run(kBinary + " partition builtin:key -k 16 --cells 1500 --threads " +
                       std::to_string(threads) + " -o '" + out.string() + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    if (first.empty())
      first = slurp(out);
    else
      EXPECT_EQ(slurp(out), first) << threads << " threads";
  }
}

}  // namespace
}  // namespace paraquad::test

namespace paraquad::test {
namespace {

TEST(PartitionCli, MetisOnATriangulationAgreesWithTheCheckerAndIsConnected) {
  TempDir dir;
  const auto rep = partition_agrees_with_checker(dir, "builtin:pipe:800", "-k 8 --method metis");
  EXPECT_EQ(rep["partition"]["k"], 8);
  EXPECT_TRUE(rep["partition"]["connected"].get<bool>());
  EXPECT_FALSE(rep.contains("cvt"));
}

// The Gulf of Mexico in metres: triangles from ~10^3 m² at the 156 m shoreline segments to
// ~10^9 m² offshore, 2 840 islands (holes). The weights must scale to METIS's 32-bit
// integers without overflow and without flattening the small ones to zero.
TEST(PartitionCli, MetisOnTheGulfScalesItsWeightsWithoutOverflow) {
  TempDir dir;
  const auto report = (dir / "r.json").string();
  // (The checker agrees on this run too — 16 parts, R_W 1.0187 — but needs ≈ 45 s here.)
  const auto r =
      run(kBinary + " partition '" + kData +
          "/gulf_of_mexico.poly.gz' -k 16 --method metis --size 40000 --report '" + report + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rep = nlohmann::json::parse(slurp(report));
  const auto& p = rep["partition"];
  EXPECT_EQ(p["k"], 16);
  EXPECT_TRUE(p["connected"].get<bool>());
  EXPECT_LT(p["R_W"].get<double>(), 1.10);  // METIS's own tolerance, not only positive areas
  double total = 0.0;
  for (const auto& a : p["areas"]) total += a.get<double>();
  EXPECT_NEAR(total, 1.5339e12, 1e-4 * 1.5339e12);  // every triangle in some part
}

TEST(PartitionCli, MaddAgreesWithTheCheckerAndIsConnected) {
  TempDir dir;
  const auto rep = partition_agrees_with_checker(dir, "builtin:key", "-k 16 --method madd");
  EXPECT_EQ(rep["partition"]["k"], 16);
  EXPECT_TRUE(rep["partition"]["connected"].get<bool>());
  EXPECT_LT(rep["partition"]["R_W"].get<double>(), 1.35);
}

TEST(PartitionCli, ExactOnTwoHundredCellsOrFewerAgreesWithTheChecker) {
  TempDir dir;
  const auto rep =
      partition_agrees_with_checker(dir, "builtin:key", "-k 2 --cells 80 --method exact");
  EXPECT_EQ(rep["partition"]["k"], 2);
  EXPECT_TRUE(rep["partition"]["connected"].get<bool>());
  const auto big = run(kBinary + " partition builtin:key -k 2 --cells 400 --method exact");
  EXPECT_EQ(big.status, 2);
  EXPECT_NE(big.err.find("at most 200"), std::string::npos) << big.err;
}

TEST(PartitionCli, AngleTermLowersTheAngleDeviation) {
  TempDir dir;
  const auto plain =
      partition_agrees_with_checker(dir, "builtin:key", "-k 16 --cells 1500 --angle-weight 0");
  const auto angled =
      partition_agrees_with_checker(dir, "builtin:key", "-k 16 --cells 1500 --angle-weight 1");
  EXPECT_LE(angled["partition"]["delta_theta"].get<double>(),
            plain["partition"]["delta_theta"].get<double>());
  EXPECT_TRUE(angled["partition"]["connected"].get<bool>());
}

}  // namespace
}  // namespace paraquad::test
