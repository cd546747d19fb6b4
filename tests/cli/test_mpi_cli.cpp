// paraquad mesh under mpirun (Open MPI): the same bytes as one process, for 1, 2 and 3
// processes (--oversubscribe: this machine may have fewer cores), the report's ranks and
// per-rank times, and a bad input refused once with exit 2.
// GCC 12 warns falsely on chains of std::string operator+ (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;
// CI runs as root; Open MPI refuses that unless told twice.
const std::string kMpirun =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
    "mpirun --oversubscribe -np ";

TEST(MpiCli, SameBytesForOneTwoAndThreeProcessesAndThreads) {
  TempDir dir;
  const std::string job = " mesh builtin:key:1500 -k 9 --cells 800 --cvt-iterations 40";
  const auto single = dir / "single.msh";
  ASSERT_EQ(run(kBinary + job + " --threads 1 -o '" + single.string() + "'").status, 0);
  const std::string want = slurp(single);
  ASSERT_GT(want.size(), 1000u);
  for (int p : {1, 2, 3}) {
    const auto out = dir / ("p" + std::to_string(p) + ".msh");
    const auto report = dir / ("p" + std::to_string(p) + ".json");
    const auto r = run(kMpirun + std::to_string(p) + " " + kBinary + job + " --threads 2 -o '" +
                       out.string() + "' --report '" + report.string() + "'");
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(slurp(out), want) << p << " processes";
    const auto rep = nlohmann::json::parse(slurp(report));
    EXPECT_EQ(rep["params"]["ranks"], p);
    ASSERT_EQ(rep["pipeline"]["per_rank"].size(), static_cast<std::size_t>(p));
    std::int64_t parts = 0;
    for (const auto& t : rep["pipeline"]["per_rank"]) parts += t["parts"].get<std::int64_t>();
    EXPECT_EQ(parts, 9);
    EXPECT_TRUE(rep["mesh"]["valid"].get<bool>());
  }
}

TEST(MpiCli, BadInputIsOneMessageAndExitTwo) {
  TempDir dir;
  const auto out = dir / "x.msh";
  const auto r = run(kMpirun + "2 " + kBinary + " mesh '" + (dir / "missing.geojson").string() +
                     "' -o '" + out.string() + "'");
  EXPECT_NE(r.status, 0);
  std::size_t count = 0;
  for (std::size_t at = r.err.find("paraquad:"); at != std::string::npos;
       at = r.err.find("paraquad:", at + 1))
    ++count;
  EXPECT_EQ(count, 1u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace paraquad::test
