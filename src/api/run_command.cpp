// run_command: the library's calls run the command line's commands (app/), so that the
// same options give the same mesh, report and files.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <new>
#include <thread>

#include "api_detail.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "pipeline/exchange.hpp"

// The public headers last (api_detail.hpp says why).
// clang-format off
#include "paraquad/error.hpp"
// clang-format on

namespace paraquad::detail {

void translate_errors(bool region_errors, const std::function<void()>& body) {
  try {
    body();
  } catch (const api::Error&) {
    throw;
  } catch (const InputError& e) {
    if (region_errors) throw api::InvalidRegion(e.what());
    throw api::InvalidInput(e.what());
  } catch (const std::bad_alloc&) {
    throw api::Error("out of memory");
  } catch (const std::exception& e) {
    throw api::Error(std::string("internal error: ") + e.what());
  }
}

std::string number_argument(double value) { return fmt::format("{}", value); }

std::vector<std::string> common_arguments(const std::string& method, int k, double size,
                                          int threads, std::uint64_t seed,
                                          const std::string& output) {
  std::vector<std::string> args{"--method", method, "-k", std::to_string(k)};
  if (size > 0) args.insert(args.end(), {"--size", number_argument(size)});
  if (threads > 0) args.insert(args.end(), {"--threads", std::to_string(threads)});
  if (seed != 0) args.insert(args.end(), {"--seed", std::to_string(seed)});
  if (!output.empty()) args.insert(args.end(), {"-o", output});
  return args;
}

CommandResult run_command(const std::string& command, const InternalRegion& region,
                          const std::vector<std::string>& arguments) {
  cli::Options options;
  CLI::App app{"paraquad"};
  auto* sub = app.add_subcommand(command);
  cli::add_options(*sub, command, options);
  // CLI11 takes the arguments last first.
  std::vector<std::string> argv{command, region.source};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  std::reverse(argv.begin(), argv.end());
  try {
    app.parse(argv);
  } catch (const CLI::ParseError& e) {
    throw api::InvalidInput(fmt::format("{} options: {}", command, e.what()));
  }
  if (options.method.empty()) options.method = cli::default_method(command);

  CommandResult result;
  translate_errors(false, [&] {
    InProcessExchange exchange;
    cli::Session session(true);
    cli::JobCapture capture;
    session.exchange = &exchange;
    session.given_region = &region;
    session.capture = &capture;
    session.ctx.threads = options.threads > 0
                              ? options.threads
                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    session.ctx.seed = options.seed;
    if (command == "mesh")
      cli::run_mesh(options, session);
    else
      cli::run_partition(options, session);
    result.report = std::move(capture.report);
    result.mesh = std::move(capture.mesh);
    result.open_tag = capture.open_tag;
    result.parts = std::move(capture.parts);
  });
  return result;
}

}  // namespace paraquad::detail
