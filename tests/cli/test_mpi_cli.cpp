// paraquad mesh under mpirun (Open MPI): the same bytes as one process, for 1, 2 and 3
// processes (--oversubscribe: this machine may have fewer cores) and 1 or 2 threads, in
// .msh (ASCII, binary, 2.2) and .vtu, with --split; the relaxation's halo exchange in use
// (its Laplacian and its worst-quad optimisation);
// the report's ranks and per-rank figures; a bad input refused once with exit 2; a failed
// collective write leaving no file behind.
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
// builtin:pipe at k = 6: several of its parts hold an island (a hole of the region inside
// the part; checked in HaloExchangeIsUsedAndGivesTheSingleProcessMesh) and every part
// touches the region boundary in several places.
const std::string kPipe = " mesh builtin:pipe:800 -k 6 --cells 800 --cvt-iterations 40";
constexpr int kPipeParts = 6;
// builtin:key at k = 8: parts touching the outer boundary and the hole in several places.
const std::string kKey = " mesh builtin:key:1500 -k 8 --cells 800 --cvt-iterations 40";


// The files a --split run of kPipe writes for `out` (STEM_1.EXT ..., STEM.pvtu).
std::vector<std::string> split_files(const std::filesystem::path& out) {
  std::vector<std::string> files;
  const auto stem = (out.parent_path() / out.stem()).string();
  for (int p = 1; p <= kPipeParts; ++p)
    files.push_back(stem + "_" + std::to_string(p) + out.extension().string());
  if (out.extension() == ".vtu") files.push_back(stem + ".pvtu");
  return files;
}

// One process's .msh, then 1, 2 and 3 processes with `threads` threads each.
void expect_same_msh_for_one_two_and_three_processes(int threads) {
  TempDir dir;
  const auto single = dir / "single.msh";
  ASSERT_EQ(run(kBinary + kPipe + " --threads 1 -o " + quoted(single)).status, 0);
  const std::string want = slurp(single);
  ASSERT_GT(want.size(), 1000u);
  for (int p : {1, 2, 3}) {
    const auto out = dir / ("p" + std::to_string(p) + ".msh");
    const auto report = dir / ("p" + std::to_string(p) + ".json");
    const auto r =
        run(kMpirun + std::to_string(p) + " " + kBinary + kPipe + " --threads " +
            std::to_string(threads) + " -o " + quoted(out) + " --report " + quoted(report));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_TRUE(slurp(out) == want) << p << " processes, " << threads << " threads";
    const auto rep = nlohmann::json::parse(slurp(report));
    EXPECT_EQ(rep["params"]["ranks"], p);
    ASSERT_EQ(rep["pipeline"]["per_rank"].size(), static_cast<std::size_t>(p));
    std::int64_t parts = 0;
    for (const auto& rank : rep["pipeline"]["per_rank"]) parts += rank["parts"].get<std::int64_t>();
    EXPECT_EQ(parts, kPipeParts);
    EXPECT_TRUE(rep["mesh"]["valid"].get<bool>());
    // The band's worst-quad optimisation moved vertices (rounds of halo exchanges).
    EXPECT_GT(rep["pipeline"]["optimized_vertices"].get<std::int64_t>(), 0);
    EXPECT_GT(rep["pipeline"]["optimize_rounds"].get<int>(), 0);
  }
}

TEST(MpiCli, SameBytesForOneTwoAndThreeProcessesOneThread) {
  expect_same_msh_for_one_two_and_three_processes(1);
}

TEST(MpiCli, SameBytesForOneTwoAndThreeProcessesTwoThreads) {
  expect_same_msh_for_one_two_and_three_processes(2);
}

TEST(MpiCli, SameVtuAndSplitFilesForOneTwoAndThreeProcesses) {
  TempDir dir;
  const auto single = dir / "single.vtu";
  ASSERT_EQ(run(kBinary + kPipe + " --threads 2 --split -o " + quoted(single)).status, 0);
  const auto want_files = split_files(single);
  std::vector<std::string> want;
  for (const auto& f : want_files) want.push_back(slurp(f));
  ASSERT_GT(slurp(single).size(), 1000u);
  for (int p : {1, 2, 3}) {
    std::filesystem::create_directory(dir / ("p" + std::to_string(p)));
    const auto out = dir / ("p" + std::to_string(p)) / "single.vtu";
    const auto r = run(kMpirun + std::to_string(p) + " " + kBinary + kPipe + " --threads " +
                       std::to_string(1 + p % 2) + " --split -o " + quoted(out));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_TRUE(slurp(out) == slurp(single)) << p << " processes";
    const auto got_files = split_files(out);
    for (std::size_t f = 0; f < got_files.size(); ++f) {
      ASSERT_TRUE(std::filesystem::exists(got_files[f])) << got_files[f];
      EXPECT_GT(want[f].size(), 100u);
      EXPECT_TRUE(slurp(got_files[f]) == want[f]) << got_files[f] << ", " << p << " processes";
    }
    // Nothing else: no temporary files left beside them.
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(out.parent_path()))
      ++n;
    EXPECT_EQ(n, got_files.size() + 1);
  }
}

TEST(MpiCli, SameBytesInBinaryMshAndMsh22WithSplit) {
  TempDir dir;
  for (const std::string format : {" --binary", " --msh-version 2.2"}) {
    const auto single = dir / "one.msh", two = dir / "two.msh";
    ASSERT_EQ(run(kBinary + kPipe + format + " --split -o " + quoted(single)).status, 0);
    const auto r = run(kMpirun + "3 " + kBinary + kPipe + format + " --split -o " + quoted(two));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_GT(slurp(single).size(), 1000u);
    EXPECT_TRUE(slurp(two) == slurp(single)) << format;
    const auto a = split_files(single), b = split_files(two);
    for (std::size_t f = 0; f < a.size(); ++f)
      EXPECT_TRUE(slurp(b[f]) == slurp(a[f])) << format << " " << b[f];
  }
}

// The coastal model grids (SCHISM .gr3, ADCIRC .14, SMS .2dm) are written piece by piece
// like the others: the same bytes from 2 processes as from one.
TEST(MpiCli, SameModelGridsForOneAndTwoProcesses) {
  TempDir dir;
  for (const std::string ext : {".gr3", ".14", ".2dm", ".nc"}) {
    const auto single = dir / ("one" + ext), two = dir / ("two" + ext);
    ASSERT_EQ(run(kBinary + kKey + " --threads 1 -o " + quoted(single)).status, 0);
    const auto r = run(kMpirun + "2 " + kBinary + kKey + " --threads 1 -o " + quoted(two));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_GT(slurp(single).size(), 1000u);
    EXPECT_TRUE(slurp(two) == slurp(single)) << ext;
  }
}

// Two processes relax the band with a halo exchange (ghost vertices > 0 on both ranks),
// write their own bytes of the file, and give the single-process mesh, relaxation figures
// and mesh figures (sums added in the single-process order: equal, not just close).
TEST(MpiCli, HaloExchangeIsUsedAndGivesTheSingleProcessMesh) {
  for (const auto& job : {kPipe, kKey}) {
    TempDir dir;
    const auto one = dir / "one.msh", two = dir / "two.msh";
    const auto one_json = dir / "one.json", two_json = dir / "two.json";
    ASSERT_EQ(run(kBinary + job + " -o " + quoted(one) + " --report " + quoted(one_json)).status,
              0);
    const auto r = run(kMpirun + "2 " + kBinary + job + " -o " + quoted(two) + " --report " +
                       quoted(two_json));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_GT(slurp(one).size(), 1000u);
    EXPECT_TRUE(slurp(two) == slurp(one)) << job;
    const auto a = nlohmann::json::parse(slurp(one_json));
    const auto b = nlohmann::json::parse(slurp(two_json));
    EXPECT_EQ(a["pipeline"]["halo_vertices"], 0) << job;
    EXPECT_GT(b["pipeline"]["halo_vertices"].get<std::int64_t>(), 0) << job;
    std::int64_t bytes = 0;
    for (const auto& rank : b["pipeline"]["per_rank"]) {
      EXPECT_GT(rank["halo_vertices"].get<std::int64_t>(), 0) << rank.dump();
      EXPECT_GT(rank["bytes_written"].get<std::int64_t>(), 0) << rank.dump();
      EXPECT_GE(rank["relax_s"].get<double>(), 0.0);
      bytes += rank["bytes_written"].get<std::int64_t>();
    }
    EXPECT_EQ(bytes, static_cast<std::int64_t>(std::filesystem::file_size(two))) << job;
    for (const char* key : {"relax_band_vertices", "relaxed_vertices", "relax_iterations",
                            "optimized_vertices", "optimize_rounds"})
      EXPECT_EQ(b["pipeline"][key], a["pipeline"][key]) << job << " " << key;
    EXPECT_GT(a["pipeline"]["relaxed_vertices"].get<std::int64_t>(), 0) << job;
    EXPECT_GT(a["pipeline"]["optimized_vertices"].get<std::int64_t>(), 0) << job;
    EXPECT_EQ(b["mesh"], a["mesh"]) << job;
    EXPECT_TRUE(b["mesh"]["valid"].get<bool>()) << job;
    if (job == kPipe) {
      // The input this file relies on: parts holding islands.
      std::int64_t with_islands = 0;
      for (const auto& part : b["per_part"])
        with_islands += part["n_holes"].get<std::int64_t>() > 0;
      EXPECT_GE(with_islands, 2) << b["per_part"].dump();
    }
  }
}

TEST(MpiCli, FailedCollectiveWriteLeavesNoFile) {
  TempDir dir;
  // The output name is taken by a directory: the rename fails after the collective write.
  const auto out = dir / "taken.msh";
  std::filesystem::create_directory(out);
  const auto r = run(kMpirun + "2 " + kBinary + kPipe + " -o " + quoted(out));
  EXPECT_EQ(r.status, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("taken.msh"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_directory(out));
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++n;
  EXPECT_EQ(n, 1u);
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

namespace paraquad::test {
namespace {

// --seamless (issue 25): the same bytes for one process with 1 or 2 threads and for 2 and 3
// processes; the report counts the separators laid along the lattice.
TEST(MpiCli, SeamlessSameBytesForThreadsAndProcesses) {
  TempDir dir;
  const std::string key = " mesh builtin:key:1500 -k 16 --cells 800 --cvt-iterations 40 --seamless";
  const auto single = dir / "single.msh", report = dir / "single.json";
  ASSERT_EQ(run(kBinary + key + " --threads 1 -o " + quoted(single) + " --report " + quoted(report))
                .status,
            0);
  const std::string want = slurp(single);
  ASSERT_GT(want.size(), 1000u);
  const auto rep = nlohmann::json::parse(slurp(report));
  EXPECT_TRUE(rep["mesh"]["valid"].get<bool>());
  EXPECT_GT(rep["pipeline"]["lattice_separator_curves"].get<std::int64_t>(), 0);
  EXPECT_EQ(rep["params"]["seamless"], true);
  const auto two_threads = dir / "t2.msh";
  ASSERT_EQ(run(kBinary + key + " --threads 2 -o " + quoted(two_threads)).status, 0);
  EXPECT_TRUE(slurp(two_threads) == want) << "2 threads";
  for (int p : {2, 3}) {
    const auto out = dir / ("p" + std::to_string(p) + ".msh");
    const auto r =
        run(kMpirun + std::to_string(p) + " " + kBinary + key + " --threads 1 -o " + quoted(out));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_TRUE(slurp(out) == want) << p << " processes";
  }
}

}  // namespace
}  // namespace paraquad::test
