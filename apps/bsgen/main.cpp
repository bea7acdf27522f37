// bsgen command line: parses options, reports progress and errors, calls library functions. No algorithm lives here;
// each subcommand is one cmd_*.cpp (commands.hpp).
//
// Exit codes: 0 success; 2 bad input or impossible options (message "bsgen: error: file:line: problem"); 1 internal
// failure. 130 (143): interrupted by SIGINT (SIGTERM), no partial output left.

#include <omp.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "bsgen/core/cancellation.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_st("bsgen");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%^%l%$: %v");

  CLI::App app{"bsgen: load-balancing-aware block-structured grids for ocean domains (Zint et al., IMR 2022)"};
  app.require_subcommand(1);
  bsgen::cli::Common common;
  app.add_flag("-q,--quiet", common.quiet, "print errors only");
  app.add_flag("-v,--verbose", common.verbose, "print every warning and more detail");
  app.add_option("--threads", common.threads, "worker threads (default: all cores)")->check(CLI::PositiveNumber);

  using Adder = bsgen::cli::Action (*)(CLI::App&, const bsgen::cli::Common&);
  const Adder adders[] = {bsgen::cli::add_example_command, bsgen::cli::add_info_command,
                          bsgen::cli::add_convert_command, bsgen::cli::add_blocks_command,
                          bsgen::cli::add_generate_command};
  std::vector<std::pair<CLI::App*, bsgen::cli::Action>> commands;
  for (Adder add : adders) {
    bsgen::cli::Action action = add(app, common);
    commands.emplace_back(app.get_subcommands({}).back(), std::move(action));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (common.quiet) spdlog::set_level(spdlog::level::err);
  if (common.threads > 0) omp_set_num_threads(common.threads);

  try {
    bsgen::install_cancellation_handlers(); // Ctrl-C unwinds: temporary files are removed, exit 130
    for (auto& [cmd, action] : commands)
      if (cmd->parsed()) return action();
  } catch (const bsgen::Cancelled& e) {
    spdlog::error("{}", e.what());
    return 128 + e.signal_number();
  } catch (const bsgen::InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const bsgen::OptionError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return 1;
  }
  return 0;
}
