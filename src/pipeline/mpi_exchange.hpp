// paraquad — the Exchange of exchange.hpp over the ranks of mpirun (Open MPI): byte
// exchanges chunked below MPI's int counts, reductions with MPI_Allreduce, the output file
// written collectively with MPI-IO. Its own library (paraquad_pipeline_mpi), so that only
// what runs under mpirun links MPI.
#pragma once

#include "pipeline/exchange.hpp"

namespace paraquad {

class MpiExchange final : public Exchange {
 public:
  /// True when the environment says mpirun (or another PMI launcher) started this process.
  static bool launched_by_mpirun();

  /// Initialises MPI (MPI_THREAD_FUNNELED: only the calling thread talks to MPI);
  /// finalised by the destructor. One per process.
  MpiExchange(int* argc, char*** argv);
  ~MpiExchange() override;
  MpiExchange(const MpiExchange&) = delete;
  MpiExchange& operator=(const MpiExchange&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::vector<char>> alltoall(const std::vector<std::vector<char>>& out) override;
  std::vector<std::vector<char>> allgather(const std::vector<char>& mine) override;
  void broadcast(std::vector<char>& bytes, int root) override;
  void pass(std::span<double> values, int from, int to) override;
  void sum(std::span<std::int64_t> values) override;
  void min(std::span<std::int32_t> values) override;
  void min(std::span<double> values) override;
  void max(std::span<double> values) override;
  std::int64_t write_file(const std::string& path, std::span<const FileSegment> segments) override;
  using Exchange::sum;

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace paraquad
