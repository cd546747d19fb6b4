#include "pipeline/mpi_exchange.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdlib>

#include "core/error.hpp"

namespace paraquad {
namespace {

// Messages and file pieces go in chunks of at most 1 GiB (MPI counts are int).
constexpr std::size_t kChunk = std::size_t{1} << 30;

int count_of(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw InternalError(fmt::format("{}: more than 2^31 values in one MPI call", what));
  return static_cast<int>(n);
}

}  // namespace

bool MpiExchange::launched_by_mpirun() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(var)) return true;
  return false;
}

MpiExchange::MpiExchange(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiExchange::~MpiExchange() { MPI_Finalize(); }

std::vector<std::vector<char>> MpiExchange::alltoall(const std::vector<std::vector<char>>& out) {
  std::vector<int> scount(size_), rcount(size_), sdispl(size_, 0), rdispl(size_, 0);
  std::size_t sent = 0;
  for (int r = 0; r < size_; ++r)
    scount[r] = count_of(out[r].size(), "exchange"), sent += out[r].size();
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) rdispl[r] = count_of(total, "exchange"), total += rcount[r];
  count_of(total, "exchange");
  std::vector<char> sbuf;
  sbuf.reserve(sent);
  for (int r = 0; r < size_; ++r) {
    sdispl[r] = count_of(sbuf.size(), "exchange");
    sbuf.insert(sbuf.end(), out[r].begin(), out[r].end());
  }
  std::vector<char> rbuf(total);
  MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPI_BYTE, rbuf.data(), rcount.data(),
                rdispl.data(), MPI_BYTE, MPI_COMM_WORLD);
  std::vector<std::vector<char>> in(size_);
  for (int r = 0; r < size_; ++r)
    in[r].assign(rbuf.begin() + rdispl[r], rbuf.begin() + rdispl[r] + rcount[r]);
  return in;
}

std::vector<std::vector<char>> MpiExchange::allgather(const std::vector<char>& mine) {
  int n = count_of(mine.size(), "gather");
  std::vector<int> counts(size_), displ(size_, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) displ[r] = count_of(total, "gather"), total += counts[r];
  count_of(total, "gather");
  std::vector<char> all(std::max<std::size_t>(1, total));
  MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), displ.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  std::vector<std::vector<char>> out(size_);
  for (int r = 0; r < size_; ++r)
    out[r].assign(all.begin() + displ[r], all.begin() + displ[r] + counts[r]);
  return out;
}

void MpiExchange::broadcast(std::vector<char>& bytes, int root) {
  std::uint64_t n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  bytes.resize(n);
  for (std::size_t off = 0; off < n; off += kChunk)
    MPI_Bcast(bytes.data() + off, static_cast<int>(std::min(kChunk, n - off)), MPI_BYTE, root,
              MPI_COMM_WORLD);
}

void MpiExchange::pass(std::span<double> values, int from, int to) {
  const int n = count_of(values.size(), "pass");
  if (rank_ == from) MPI_Send(values.data(), n, MPI_DOUBLE, to, 7, MPI_COMM_WORLD);
  if (rank_ == to)
    MPI_Recv(values.data(), n, MPI_DOUBLE, from, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

void MpiExchange::sum(std::span<std::int64_t> v) {
  if (!v.empty())
    MPI_Allreduce(MPI_IN_PLACE, v.data(), count_of(v.size(), "sum"), MPI_INT64_T, MPI_SUM,
                  MPI_COMM_WORLD);
}

void MpiExchange::min(std::span<std::int32_t> v) {
  if (!v.empty())
    MPI_Allreduce(MPI_IN_PLACE, v.data(), count_of(v.size(), "min"), MPI_INT32_T, MPI_MIN,
                  MPI_COMM_WORLD);
}

void MpiExchange::min(std::span<double> v) {
  if (!v.empty())
    MPI_Allreduce(MPI_IN_PLACE, v.data(), count_of(v.size(), "min"), MPI_DOUBLE, MPI_MIN,
                  MPI_COMM_WORLD);
}

void MpiExchange::max(std::span<double> v) {
  if (!v.empty())
    MPI_Allreduce(MPI_IN_PLACE, v.data(), count_of(v.size(), "max"), MPI_DOUBLE, MPI_MAX,
                  MPI_COMM_WORLD);
}

std::int64_t MpiExchange::write_file(const std::string& path,
                                     std::span<const FileSegment> segments) {
  // This rank's segments formatted; every segment's length known to every rank, so each
  // knows where its bytes go.
  std::vector<std::string> bytes(segments.size());
  std::vector<std::int64_t> length(segments.size(), 0);
  std::string error;
  try {
    for (std::size_t s = 0; s < segments.size(); ++s)
      if (segments[s].rank == rank_) {
        segments[s].produce([&](const char* b, std::size_t n) { bytes[s].append(b, n); });
        length[s] = static_cast<std::int64_t>(bytes[s].size());
      }
  } catch (const std::exception& e) {
    error = e.what();
  }
  throw_if_any(error);
  sum(length);
  struct Piece {
    std::uint64_t at;
    const char* data;
    int n;
  };
  std::vector<Piece> pieces;
  std::uint64_t offset = 0;
  std::int64_t mine = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const auto& b = bytes[s];
    for (std::size_t off = 0; off < b.size(); off += kChunk)
      pieces.push_back(
          {offset + off, b.data() + off, static_cast<int>(std::min(kChunk, b.size() - off))});
    mine += static_cast<std::int64_t>(b.size());
    offset += static_cast<std::uint64_t>(length[s]);
  }
  std::int64_t calls = static_cast<std::int64_t>(pieces.size());
  MPI_Allreduce(MPI_IN_PLACE, &calls, 1, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD);
  MPI_File fh;
  const int rc = MPI_File_open(MPI_COMM_WORLD, path.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY,
                               MPI_INFO_NULL, &fh);
  if (any(rc != MPI_SUCCESS)) {
    if (rc == MPI_SUCCESS) MPI_File_close(&fh);
    throw InternalError(fmt::format("{}: cannot create the file", path));
  }
  bool ok = MPI_File_set_size(fh, static_cast<MPI_Offset>(offset)) == MPI_SUCCESS;
  for (std::int64_t c = 0; c < calls; ++c) {
    MPI_Status status;
    const bool have = c < static_cast<std::int64_t>(pieces.size());
    const Piece p = have ? pieces[c] : Piece{0, nullptr, 0};
    int count = 0;
    const int r =
        MPI_File_write_at_all(fh, static_cast<MPI_Offset>(p.at), p.data, p.n, MPI_BYTE, &status);
    if (r == MPI_SUCCESS) MPI_Get_count(&status, MPI_BYTE, &count);
    ok = ok && r == MPI_SUCCESS && count == p.n;
  }
  ok = MPI_File_close(&fh) == MPI_SUCCESS && ok;
  if (any(!ok)) throw InternalError(fmt::format("{}: write failed (disk full?)", path));
  return mine;
}

}  // namespace paraquad
