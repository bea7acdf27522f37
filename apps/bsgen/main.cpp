// bsgen command line: parses options, reports progress and errors, calls library functions. No algorithm lives here;
// each subcommand is one cmd_*.cpp (commands.hpp).
//
// Exit codes: 0 success; 2 bad input or impossible options (message "bsgen: error: file:line: problem"); 1 internal
// failure. 130 (143): interrupted by SIGINT (SIGTERM), no partial output left.

#include <string>
#include <vector>

#include <omp.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "bsgen/core/cancellation.hpp"
#include "bsgen/core/heap_tuning.hpp"
#include "commands.hpp"

namespace {

/// `--config FILE` may be given anywhere (CLI11 reads it only on the main app, before the subcommand): move it to
/// the front so `bsgen generate --config run.toml` and `bsgen --config run.toml generate` mean the same.
std::vector<std::string> config_first(int argc, char** argv, std::string& config) {
  std::vector<std::string> args(argv, argv + argc), front{args[0]}, rest;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--config" && i + 1 < args.size()) {
      config = args[i + 1];
      front.push_back(args[i]);
      front.push_back(args[++i]);
    } else if (args[i].rfind("--config=", 0) == 0) {
      config = args[i].substr(9);
      front.push_back(args[i]);
    } else {
      rest.push_back(args[i]);
    }
  }
  front.insert(front.end(), rest.begin(), rest.end());
  return front;
}

} // namespace

int main(int argc, char** argv) {
  bsgen::reexec_with_huge_page_heap(argv);
  bsgen::keep_freed_memory();
  auto logger = spdlog::stderr_color_st("bsgen");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%^%l%$: %v");

  CLI::App app{"bsgen: load-balancing-aware block-structured grids for ocean domains (Zint et al., IMR 2022)"};
  bsgen::cli::Common common;
  bsgen::cli::add_main_options(app, common);
  app.footer("Examples:\n"
             "  bsgen example archipelago -o arch.14\n"
             "  bsgen info bahamas.14\n"
             "  bsgen check my_mesh.14        (every quirk and problem, with line numbers)\n"
             "  bsgen generate bahamas.14 --blocks 84 --block-elements 2048 --ranks 4 -o bahamas_grid\n"
             "  bsgen generate gulf_of_mexico.14 -b 300 -U 128 -P 12 --stages --zoom -1.0e6,2.6e6,-0.6e6,3.1e6 -o gom\n"
             "  bsgen --config gom/config.toml generate -o gom2     (repeat a run from its effective config)\n"
             "Run 'bsgen COMMAND --help' for a command's options.");

  using Adder = bsgen::cli::Action (*)(CLI::App&, const bsgen::cli::Common&);
  const Adder adders[] = {
      bsgen::cli::add_example_command, bsgen::cli::add_info_command,     bsgen::cli::add_convert_command,
      bsgen::cli::add_blocks_command,  bsgen::cli::add_generate_command, bsgen::cli::add_simulate_command,
      bsgen::cli::add_compare_command, bsgen::cli::add_check_command,    bsgen::cli::add_audit_command};
  std::vector<std::pair<CLI::App*, bsgen::cli::Action>> commands;
  for (Adder add : adders) {
    bsgen::cli::Action action = add(app, common);
    commands.emplace_back(app.get_subcommands({}).back(), std::move(action));
  }

  std::string config;
  std::vector<std::string> args = config_first(argc, argv, config);
  std::vector<char*> cargs;
  for (auto& a : args)
    cargs.push_back(a.data());
  try {
    app.parse(static_cast<int>(cargs.size()), cargs.data());
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e); // --help, --version
    spdlog::error("{}", bsgen::cli::parse_error_message(app, e, args, config));
    return 2;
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
