// paraquad CLI — small MPI helpers shared by the distributed stages: byte buffers of plain
// values, point-to-point and all-to-all byte exchanges (chunked: MPI counts are int), and
// global reductions. Every function is collective over MPI_COMM_WORLD unless it says not.
#pragma once

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace paraquad::cli::mpi {

/// A byte buffer of plain values.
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
/// Reads what a Writer wrote, in the same order.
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
    if (n) std::memcpy(v.data(), bytes.data() + at, n * sizeof(T));
    at += n * sizeof(T);
    return v;
  }
};

// Messages larger than 2^31 bytes go in chunks (MPI counts are int).
constexpr std::size_t kChunk = std::size_t{1} << 30;

/// Sends `b` to rank `to` (point to point).
inline void send_bytes(const std::vector<char>& b, int to) {
  const std::uint64_t n = b.size();
  MPI_Send(&n, 1, MPI_UINT64_T, to, 0, MPI_COMM_WORLD);
  for (std::size_t off = 0; off < n; off += kChunk)
    MPI_Send(b.data() + off, static_cast<int>(std::min(kChunk, n - off)), MPI_BYTE, to, 1,
             MPI_COMM_WORLD);
}

/// Receives what send_bytes sent from rank `from` (point to point).
inline std::vector<char> receive_bytes(int from) {
  std::uint64_t n = 0;
  MPI_Recv(&n, 1, MPI_UINT64_T, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::vector<char> b(n);
  for (std::size_t off = 0; off < n; off += kChunk)
    MPI_Recv(b.data() + off, static_cast<int>(std::min(kChunk, n - off)), MPI_BYTE, from, 1,
             MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

/// All-to-all of byte buffers: out[r] goes to rank r; returns what each rank sent here.
/// For halo-sized messages (each under 2^31 bytes in total).
inline std::vector<std::vector<char>> alltoall_bytes(const std::vector<std::vector<char>>& out) {
  const int size = static_cast<int>(out.size());
  std::vector<int> scount(size), rcount(size), sdispl(size, 0), rdispl(size, 0);
  for (int r = 0; r < size; ++r) scount[r] = static_cast<int>(out[r].size());
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::vector<char> sbuf, rbuf;
  for (int r = 0; r < size; ++r) {
    sdispl[r] = static_cast<int>(sbuf.size());
    sbuf.insert(sbuf.end(), out[r].begin(), out[r].end());
  }
  std::size_t total = 0;
  for (int r = 0; r < size; ++r) rdispl[r] = static_cast<int>(total), total += rcount[r];
  if (total > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
      sbuf.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InternalError("halo exchange larger than 2 GB");
  rbuf.resize(total);
  MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPI_BYTE, rbuf.data(), rcount.data(),
                rdispl.data(), MPI_BYTE, MPI_COMM_WORLD);
  std::vector<std::vector<char>> in(size);
  for (int r = 0; r < size; ++r)
    in[r].assign(rbuf.begin() + rdispl[r], rbuf.begin() + rdispl[r] + rcount[r]);
  return in;
}

/// Global sum of an integer.
inline std::int64_t sum(std::int64_t v) {
  std::int64_t out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

/// Global or of a flag.
inline bool any(bool v) {
  int in = v ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return out != 0;
}

/// Element-wise global reduction of a vector (in place), with `op` on `type`.
template <class T>
void allreduce(std::vector<T>& v, MPI_Datatype type, MPI_Op op) {
  if (v.empty()) return;
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), type, op, MPI_COMM_WORLD);
}

/// Every rank's `text`, on rank 0 (rank order); empty elsewhere.
inline std::vector<std::string> gather_strings(const std::string& text) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int n = static_cast<int>(text.size());
  std::vector<int> counts(size), displ(size, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < size; ++r) displ[r] = total, total += counts[r];
  std::vector<char> all(rank == 0 ? std::max(1, total) : 1);
  MPI_Gatherv(text.data(), n, MPI_CHAR, all.data(), counts.data(), displ.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (rank == 0)
    for (int r = 0; r < size; ++r) out.emplace_back(all.data() + displ[r], counts[r]);
  return out;
}

/// Throws InternalError on every rank when `error` is non-empty on any: rank 0's message
/// is the first non-empty one, prefixed with its rank when that is not 0.
inline void throw_if_any(const std::string& error) {
  if (!any(!error.empty())) return;
  const auto all = gather_strings(error);
  std::string message = "failed on another process";
  for (std::size_t r = 0; r < all.size(); ++r)
    if (!all[r].empty()) {
      message = r == 0 ? all[r] : "process " + std::to_string(r) + ": " + all[r];
      break;
    }
  throw InternalError(message);
}

}  // namespace paraquad::cli::mpi
