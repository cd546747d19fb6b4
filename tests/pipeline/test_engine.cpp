// The pipeline's engine (pipeline/distributed.hpp) from the library, over whatever
// processes run this binary: alone it uses an InProcessExchange, under mpirun an
// MpiExchange (ctest runs it both ways, on the same cases). On every process count the
// engine's file is byte for byte what the whole-mesh writer (io/write_mesh) writes for the
// merged mesh of the one-process pipeline, its figures are assess_quality's on that mesh,
// and its relaxation figures and node positions are those of one process.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "pipeline/distributed.hpp"
#include "pipeline/mpi_exchange.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

Exchange* g_exchange = nullptr;  // set by main: this process's exchange

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Case {
  std::string region;
  std::string method;
  int k;
  int threads;
  std::string extension;
  MshFormat format;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.region << " " << c.method << " k=" << c.k << " threads=" << c.threads << c.extension;
}

class Engine : public ::testing::TestWithParam<Case> {};

TEST_P(Engine, SameBytesAndFiguresAsTheMergedMesh) {
  Exchange& ex = *g_exchange;
  const Case& c = GetParam();
  Region region = make_builtin(c.region);
  validate_region(region, Context{});
  PipelineOptions o;
  o.partition.method = c.method;
  o.partition.k = c.k;
  o.partition.cvt.cells = 800;
  o.partition.cvt.iterations = 40;
  Context ctx;
  ctx.threads = c.threads;

  // The whole pipeline in this process alone, merged, written by the whole-mesh writer.
  const PipelineResult alone = mesh_partitioned(region, o, ctx);
  const MeshQuality want = assess_quality(alone.mesh, &alone.prepared);
  ASSERT_TRUE(want.valid);

  // The engine over every process of this run.
  PipelineResult plan = plan_partitioned(region, o, ctx);
  DistributedMesh dm = mesh_parts_distributed(ex, plan, o, ctx);
  relax_distributed(ex, plan, o, ctx, dm);
  const MeshQuality got = assess_quality_distributed(ex, plan, dm, ctx);
  EXPECT_EQ(got.valid, want.valid);
  EXPECT_EQ(got.n_vertices, want.n_vertices);
  EXPECT_EQ(got.n_quads, want.n_quads);
  EXPECT_EQ(got.sj_mean, want.sj_mean);  // bitwise: the same sums in the same order
  EXPECT_EQ(got.sj_std, want.sj_std);
  EXPECT_EQ(got.sj_min, want.sj_min);
  EXPECT_EQ(got.mesh_area, want.mesh_area);
  EXPECT_EQ(got.singularities, want.singularities);
  EXPECT_EQ(got.singularities_boundary, want.singularities_boundary);
  EXPECT_EQ(plan.relax_band_vertices, alone.relax_band_vertices);
  EXPECT_EQ(plan.relaxed_vertices, alone.relaxed_vertices);
  EXPECT_EQ(plan.relax_iterations_done, alone.relax_iterations_done);
  EXPECT_EQ(plan.optimized_vertices, alone.optimized_vertices);
  EXPECT_EQ(plan.optimize_rounds_done, alone.optimize_rounds_done);
  EXPECT_GT(plan.relaxed_vertices, 0);
  for (std::int64_t n = 0; n < dm.n_nodes; ++n)
    ASSERT_EQ(dm.node_coords[n], alone.mesh.coords[n]) << "node " << n;

  // One directory for every process: rank 0's.
  std::string dir =
      ex.rank() == 0
          ? (std::filesystem::temp_directory_path() / ("pq_engine_" + std::to_string(::getpid())))
                .string()
          : std::string();
  std::vector<char> bytes(dir.begin(), dir.end());
  ex.broadcast(bytes, 0);
  dir.assign(bytes.begin(), bytes.end());
  if (ex.rank() == 0) std::filesystem::create_directories(dir);
  ex.sum(std::int64_t{0});  // the directory exists before anyone writes
  const auto path = std::filesystem::path(dir) / ("engine" + c.extension);
  write_mesh_distributed(ex, plan, dm, path, c.format, false);
  const QuadMesh gathered = gather_mesh(ex, plan, dm);
  if (ex.rank() == 0) {
    const auto merged = std::filesystem::path(dir) / ("merged" + c.extension);
    write_mesh(alone.mesh, merged, c.format);
    EXPECT_TRUE(slurp(path) == slurp(merged)) << ex.size() << " processes";
    EXPECT_EQ(gathered.coords, alone.mesh.coords);
    EXPECT_EQ(gathered.quads, alone.mesh.quads);
    std::filesystem::remove_all(dir);
  } else {
    EXPECT_EQ(gathered.n_quads(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Engine,
    ::testing::Values(Case{"builtin:pipe:800", "cvt-gp", 6, 1, ".msh", MshFormat::v41_ascii},
                      Case{"builtin:key:1500", "cvt-gp", 8, 2, ".msh", MshFormat::v41_binary},
                      Case{"builtin:key:1500", "metis", 12, 1, ".vtu", MshFormat::v41_ascii},
                      Case{"builtin:pipe:800", "cvt-gp", 16, 2, ".msh", MshFormat::v22_ascii}));

TEST(Engine, InProcessExchangeIsOneProcess) {
  InProcessExchange ex;
  EXPECT_EQ(ex.rank(), 0);
  EXPECT_EQ(ex.size(), 1);
  const std::vector<std::vector<char>> out{{'a', 'b'}};
  EXPECT_EQ(ex.alltoall(out), out);
  EXPECT_EQ(ex.sum(std::int64_t{5}), 5);
  EXPECT_TRUE(ex.any(true));
  EXPECT_FALSE(ex.any(false));
  EXPECT_THROW(ex.throw_if_any("broken"), InternalError);
  EXPECT_NO_THROW(ex.throw_if_any(""));
}

TEST(Engine, ByteReaderRefusesAShortMessage) {
  ByteWriter w;
  w.put<std::int64_t>(7);
  w.put_array(std::span<const double>(std::vector<double>{1, 2, 3}));
  ByteReader in{w.bytes};
  EXPECT_EQ(in.get<std::int64_t>(), 7);
  EXPECT_EQ(in.get_array<double>(), (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(in.done());
  EXPECT_THROW(in.get<std::int32_t>(), InternalError);
  std::vector<char> cut(w.bytes.begin(), w.bytes.end() - 1);
  ByteReader short_in{cut};
  short_in.get<std::int64_t>();
  EXPECT_THROW(short_in.get_array<double>(), InternalError);
}

}  // namespace
}  // namespace paraquad

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  std::unique_ptr<paraquad::Exchange> exchange;
  if (paraquad::MpiExchange::launched_by_mpirun())
    exchange = std::make_unique<paraquad::MpiExchange>(&argc, &argv);
  else
    exchange = std::make_unique<paraquad::InProcessExchange>();
  paraquad::g_exchange = exchange.get();
  // Under mpirun only rank 0 prints.
  if (exchange->rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int status = RUN_ALL_TESTS();
  // Every process's verdict: a failure on any makes every process fail.
  const bool failed = exchange->any(status != 0);
  exchange.reset();
  return failed ? 1 : 0;
}
