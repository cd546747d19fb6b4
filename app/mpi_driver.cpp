#include "mpi_driver.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/error.hpp"

namespace paraquad::cli {
namespace {

// A byte buffer of plain values.
struct Writer {
  std::vector<char> bytes;
  template <class T>
  void put(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    const char* p = reinterpret_cast<const char*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
  }
};
struct Reader {
  const std::vector<char>& bytes;
  std::size_t at = 0;
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_array() {
    const auto n = get<std::uint64_t>();
    std::vector<T> v(n);
    std::memcpy(v.data(), bytes.data() + at, n * sizeof(T));
    at += n * sizeof(T);
    return v;
  }
};

// Messages larger than 2^31 bytes go in chunks (MPI counts are int).
constexpr std::size_t kChunk = std::size_t{1} << 30;

void send_bytes(const std::vector<char>& b, int to) {
  const std::uint64_t n = b.size();
  MPI_Send(&n, 1, MPI_UINT64_T, to, 0, MPI_COMM_WORLD);
  for (std::size_t off = 0; off < n; off += kChunk)
    MPI_Send(b.data() + off, static_cast<int>(std::min(kChunk, n - off)), MPI_BYTE, to, 1,
             MPI_COMM_WORLD);
}

std::vector<char> receive_bytes(int from) {
  std::uint64_t n = 0;
  MPI_Recv(&n, 1, MPI_UINT64_T, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::vector<char> b(n);
  for (std::size_t off = 0; off < n; off += kChunk)
    MPI_Recv(b.data() + off, static_cast<int>(std::min(kChunk, n - off)), MPI_BYTE, from, 1,
             MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

bool launched_by_mpirun() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(var)) return true;
  return false;
}

}  // namespace

MpiWorld mpi_start(int* argc, char*** argv) {
  MpiWorld w;
  if (!launched_by_mpirun()) return w;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  w.active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

void mpi_stop(const MpiWorld& w) {
  if (w.active) MPI_Finalize();
}

std::vector<RankTiming> mesh_parts_distributed(const MpiWorld& world, PipelineResult& plan,
                                               const PipelineOptions& options, const Context& ctx,
                                               std::vector<QuadMesh>& meshes) {
  const auto assignment = assign_parts(plan, world.size);
  const auto& mine = assignment[world.rank];
  const auto start = std::chrono::steady_clock::now();
  mesh_parts(plan, mine, options, ctx, meshes);
  RankTiming own{world.rank, static_cast<std::int64_t>(mine.size()),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
  std::vector<RankTiming> timings;
  if (world.rank != 0) {
    Writer w;
    w.put(own.mesh_s);
    w.put<std::uint64_t>(mine.size());
    for (const auto p : mine) {
      const auto& rep = plan.per_part[p];
      w.put(p);
      w.put(rep.seconds);
      w.put(rep.n_quads);
      w.put(rep.stats.fallback_fronts);
      w.put(rep.stats.refinements);
      w.put_array(std::vector<char>(rep.error.begin(), rep.error.end()));
      w.put_array(meshes[p].coords);
      w.put_array(meshes[p].quads);
      meshes[p] = QuadMesh{};
    }
    send_bytes(w.bytes, 0);
    return timings;
  }
  timings.push_back(own);
  for (int r = 1; r < world.size; ++r) {
    const auto bytes = receive_bytes(r);
    Reader in{bytes};
    RankTiming t{r, 0, in.get<double>()};
    const auto n = in.get<std::uint64_t>();
    t.parts = static_cast<std::int64_t>(n);
    for (std::uint64_t j = 0; j < n; ++j) {
      const auto p = in.get<std::int32_t>();
      auto& rep = plan.per_part.at(p);
      rep.seconds = in.get<double>();
      rep.n_quads = in.get<std::int64_t>();
      rep.stats.fallback_fronts = in.get<std::int64_t>();
      rep.stats.refinements = in.get<std::int64_t>();
      const auto err = in.get_array<char>();
      rep.error.assign(err.begin(), err.end());
      meshes[p].coords = in.get_array<Point>();
      meshes[p].quads = in.get_array<std::array<std::int64_t, 4>>();
    }
    timings.push_back(t);
  }
  return timings;
}

}  // namespace paraquad::cli
