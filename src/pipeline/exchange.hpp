// paraquad — what the processes sharing a partitioned mesh exchange (SPEC §3). The stages
// after the partition (mesh the parts, relax, measure, write: distributed.hpp) are written
// once against this interface; InProcessExchange runs them in one process (size 1, every
// call a no-op or a copy), MpiExchange (mpi_exchange.hpp) over the ranks of mpirun. Every
// member is collective: every rank calls it, in the same order, unless it says otherwise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace paraquad {

/// One piece of an output file: the bytes `produce` hands to its sink, formatted by
/// process `rank` alone. The pieces of a file, end to end in list order, are the file.
struct FileSegment {
  int rank = 0;
  std::function<void(const std::function<void(const char*, std::size_t)>& sink)> produce;
};

class Exchange {
 public:
  virtual ~Exchange() = default;

  virtual int rank() const = 0;  ///< this process, 0 .. size() - 1
  virtual int size() const = 0;  ///< the processes

  /// All-to-all of byte buffers: out[r] (one per rank) goes to rank r; returns what each
  /// rank sent here, by rank.
  virtual std::vector<std::vector<char>> alltoall(const std::vector<std::vector<char>>& out) = 0;
  /// Every rank's `mine`, on every rank, by rank.
  virtual std::vector<std::vector<char>> allgather(const std::vector<char>& mine) = 0;
  /// `bytes` of rank `root` on every rank.
  virtual void broadcast(std::vector<char>& bytes, int root) = 0;
  /// Point to point: rank `from` sends `values`, rank `to` receives them into `values`;
  /// only those two call it (from != to).
  virtual void pass(std::span<double> values, int from, int to) = 0;

  /// Element-wise reductions over the ranks, in place (exact: sums of integers, minima
  /// and maxima).
  virtual void sum(std::span<std::int64_t> values) = 0;
  virtual void min(std::span<std::int32_t> values) = 0;
  virtual void min(std::span<double> values) = 0;
  virtual void max(std::span<double> values) = 0;

  /// Writes `segments` end to end into `path` (created or truncated): each rank produces
  /// only its own. Returns the bytes this rank wrote; throws InternalError on every rank
  /// when the file cannot be written on any (the caller removes it).
  virtual std::int64_t write_file(const std::string& path,
                                  std::span<const FileSegment> segments) = 0;

  /// The global sum of one integer.
  std::int64_t sum(std::int64_t v);
  /// True when `v` holds on any rank.
  bool any(bool v);
  /// Throws InternalError on every rank when `error` is non-empty on any: the message is
  /// the lowest such rank's, prefixed with "process R: " when R is not 0.
  void throw_if_any(const std::string& error);
};

/// One process: rank 0 of 1. Reductions and exchanges return their input; write_file
/// streams the segments into the file in order (nothing is held in memory).
class InProcessExchange final : public Exchange {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::vector<char>> alltoall(const std::vector<std::vector<char>>& out) override;
  std::vector<std::vector<char>> allgather(const std::vector<char>& mine) override;
  void broadcast(std::vector<char>&, int) override {}
  void pass(std::span<double>, int, int) override {}
  void sum(std::span<std::int64_t>) override {}
  void min(std::span<std::int32_t>) override {}
  void min(std::span<double>) override {}
  void max(std::span<double>) override {}
  std::int64_t write_file(const std::string& path, std::span<const FileSegment> segments) override;
  using Exchange::sum;
};

/// A byte buffer of plain values, for the exchanges above.
struct ByteWriter {
  std::vector<char> bytes;
  template <class T>
  void put(const T& v) {
    append(&v, sizeof(T));
  }
  template <class T>
  void put_array(std::span<const T> v) {
    put<std::uint64_t>(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  void append(const void* data, std::size_t n);
};

/// Reads what a ByteWriter wrote, in the same order. Throws InternalError past the end.
struct ByteReader {
  std::span<const char> bytes;
  std::size_t at = 0;
  bool done() const { return at >= bytes.size(); }
  void take(void* to, std::size_t n);
  template <class T>
  T get() {
    T v;
    take(&v, sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_array() {
    const auto n = get<std::uint64_t>();
    if (n > (bytes.size() - at) / sizeof(T)) take(nullptr, bytes.size() + 1);  // throws
    std::vector<T> v(n);
    if (n) take(v.data(), n * sizeof(T));
    return v;
  }
};

}  // namespace paraquad
