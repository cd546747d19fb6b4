// paraquad mesh with a graded size field (issue 20): the options, the report's sizing
// block, the picture of the field, balance by estimated quads, and the refusal of a region
// that cannot be meshed in memory (near-touching islands) before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;

TEST(SizingCli, GradedRulesNeedSizeMinAndMax) {
  TempDir dir;
  for (const std::string extra : {"--cells-across 4", "--size-field x.tif", "--no-boundary-grading"}) {
    const auto r = run(kBinary + " mesh builtin:key --method none " + extra + " -o " +
                       quoted(dir / "k.msh"));
    EXPECT_EQ(r.status, 2) << extra;
    EXPECT_NE(r.err.find("give --size-min and --size-max"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "k.msh"));
  }
  const auto both = run(kBinary + " mesh builtin:key --size 5 --size-min 2 --size-max 20");
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("--size and --size-min"), std::string::npos) << both.err;
  const auto inverted = run(kBinary + " mesh builtin:key --size-min 20 --size-max 2");
  EXPECT_EQ(inverted.status, 2);
  EXPECT_NE(inverted.err.find("0 < --size-min < --size-max"), std::string::npos) << inverted.err;
}

TEST(SizingCli, GradedKeyFollowsTheFieldAndReportsIt) {
  TempDir dir;
  const auto r = run(kBinary + " mesh builtin:key --method none --size-min 2 --size-max 20 -o " +
                     quoted(dir / "k.msh") + " --picture-size-field " + quoted(dir / "f.png") +
                     " --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  const auto& s = report["sizing"];
  EXPECT_TRUE(s["graded"].get<bool>());
  EXPECT_EQ(s["h"].get<double>(), 20.0);
  EXPECT_NEAR(s["h_min"].get<double>(), 2.0, 1e-9);
  EXPECT_LE(s["h_max"].get<double>(), 20.0);
  const double estimated = s["estimated_quads"].get<double>();
  const double quads = report["mesh"]["n_quads"].get<double>();
  EXPECT_NEAR(quads / estimated, 1.0, 0.3) << quads << " vs " << estimated;
  EXPECT_GT(s["edge_size_ratio"]["p50"].get<double>(), 0.8);
  EXPECT_LT(s["edge_size_ratio"]["p50"].get<double>(), 1.2);
  EXPECT_TRUE(report["mesh"]["valid"].get<bool>());
  EXPECT_GT(std::filesystem::file_size(dir / "f.png"), 1000u);
  // A uniform mesh at h_min would need more than 4 times as many: the grading is real.
  EXPECT_LT(estimated, report["input"]["area"].get<double>() / (2.0 * 2.0) / 4);
}

TEST(SizingCli, GradedPartitionBalancesEstimatedQuads) {
  const auto r = run(kBinary + " mesh builtin:key -k 8 --size-min 2 --size-max 20 --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  const auto& p = report["partition"];
  ASSERT_TRUE(p.contains("R_W_estimated_quads")) << p.dump();
  EXPECT_LE(p["R_W_estimated_quads"].get<double>(), 1.10);
  EXPECT_TRUE(report["mesh"]["valid"].get<bool>());
  EXPECT_EQ(p["estimated_quads"].size(), 8u);
  std::cout << "R_W by area " << p["R_W"] << ", by estimated quads " << p["R_W_estimated_quads"]
            << ", by quads " << p["R_W_quads"] << "\n";
}

TEST(SizingCli, PartitionCommandTakesTheGradedField) {
  const auto r = run(kBinary + " partition builtin:key -k 8 --size-min 2 --size-max 20 --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  ASSERT_TRUE(report["partition"].contains("R_W_estimated_quads"));
  EXPECT_LE(report["partition"]["R_W_estimated_quads"].get<double>(), 1.10);
  EXPECT_GT(report["partition"]["R_W"].get<double>(), 1.5);  // by area: far from balanced
  EXPECT_GT(report["timing_s"]["size_field"].get<double>(), 0.0);
}

TEST(NearTouchingCli, RefusedAtOnceNamingThePlaceNoFile) {
  TempDir dir;
  write_text(dir / "near.geojson",
             R"({"type":"Polygon","coordinates":[[[0,0],[100,0],[100,100],[0,100],[0,0]],)"
             R"([[20,20],[20,50],[50,50],[50,20],[20,20]],)"
             R"([[50.0000001,20],[50.0000001,50],[80.0000001,50],[80.0000001,20],)"
             R"([50.0000001,20]]]})");
  for (const std::string method : {"none", "cvt-gp"}) {
    const auto r = run(kBinary + " mesh " + quoted(dir / "near.geojson") + " --method " + method +
                       " --size 1 -o " + quoted(dir / "near.msh"));
    EXPECT_EQ(r.status, 2) << method << r.err;
    EXPECT_NE(r.err.find("1e-07 wide"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(50, "), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "near.msh"));
  }
}

}  // namespace
}  // namespace paraquad::test
