// paraquad — command-line entry: parses the options table, runs one subcommand, and turns
// every failure into a message and the exit status of SPEC §3 (0 ok, 2 bad usage or
// input, 3 internal failure).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>
#include <thread>

#include "commands.hpp"
#include "core/error.hpp"
#include "huge_pages.hpp"
#include "pipeline/mpi_exchange.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

// The whole command line; under mpirun every process runs it, rank 0 alone speaks.
int run(int argc, char** argv, paraquad::Exchange& exchange) {
  using namespace paraquad;
  CLI::App app{"paraquad — parallel all-quadrilateral meshing of large 2D regions"};
  app.set_version_flag("--version", std::string("paraquad ") + PARAQUAD_VERSION);
  app.require_subcommand(0, 1);
  bool options_markdown = false;
  app.add_flag("--options-markdown", options_markdown,
               "Print the options reference (docs/OPTIONS.md) and exit")
      ->group("");  // hidden: for the docs

  cli::Options options;
  auto* info = app.add_subcommand("info", "Read, validate and describe a region");
  cli::add_options(*info, "info", options);
  auto* quality = app.add_subcommand("quality", "Validity and quality figures of a quad mesh");
  cli::add_options(*quality, "quality", options);
  auto* mesh = app.add_subcommand("mesh", "Mesh a region into quadrilaterals");
  cli::add_options(*mesh, "mesh", options);
  auto* partition = app.add_subcommand("partition", "Cut a region into k parts");
  cli::add_options(*partition, "partition", options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (options_markdown) {
    fmt::print("{}", cli::options_markdown());
    return 0;
  }
  if (app.get_subcommands().empty()) {
    std::fputs(app.help().c_str(), stderr);
    return kExitBadInput;
  }

  for (auto* sub : app.get_subcommands())
    if (options.method.empty()) options.method = cli::default_method(sub->get_name());

  try {
    cli::Session session;
    session.exchange = &exchange;
    if (exchange.rank() != 0) {
      session.ctx.log = [](std::string_view) {};
      session.ctx.progress = [](std::string_view, double) {};
      // Only a partitioned mesh job needs the other processes.
      if (!(mesh->parsed() && options.method != "none")) return 0;
    }
    session.ctx.threads = options.threads > 0
                              ? options.threads
                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    session.ctx.seed = options.seed;
    if (partition->parsed()) return cli::run_partition(options, session);
    if (info->parsed()) return cli::run_info(options, session);
    if (quality->parsed()) return cli::run_quality(options, session);
    if (mesh->parsed()) return cli::run_mesh(options, session);
  } catch (const InputError& e) {
    if (exchange.rank() == 0) std::fprintf(stderr, "paraquad: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "paraquad: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    if (exchange.rank() == 0) std::fprintf(stderr, "paraquad: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace

int main(int argc, char** argv) {
  paraquad::cli::restart_with_huge_pages(argv);  // may start this program again, at once
  // MPI is initialised only when mpirun started this process.
  if (!paraquad::MpiExchange::launched_by_mpirun()) {
    paraquad::InProcessExchange exchange;
    return run(argc, argv, exchange);
  }
  paraquad::MpiExchange exchange(&argc, &argv);
  return run(argc, argv, exchange);
}
