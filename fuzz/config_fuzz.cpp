// libFuzzer target: the `--config` file of `bsgen generate`, through the real command line. Each input is written to
// a private /dev/shm file and parsed as `bsgen --config FILE generate`: CLI11's TOML reader (CLI::ConfigTOML, the
// default config formatter) reads it and dispatches every key to the options that add_generate_command registered,
// with their validators. Bad input must end in a CLI11 error (CLI::Error) or bsgen::OptionError / InputError; the
// generate action itself is never run.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;

fs::path& config_path() {
  static fs::path path;
  return path;
}

void remove_config() {
  std::error_code ec;
  fs::remove(config_path(), ec);
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  config_path() = base / ("bsgen-fuzz-config-" + std::to_string(::getpid()) + ".toml");
  std::atexit(remove_config);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(config_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) bsgen::fuzz::violated("cannot write the fuzz config file");
  }
  // As main.cpp builds it: the shared options on the main app, the config option, the generate subcommand.
  CLI::App app{"bsgen"};
  bsgen::cli::Common common;
  bsgen::cli::add_main_options(app, common);
  const bsgen::cli::Action action = bsgen::cli::add_generate_command(app, common);
  (void)action;
  const std::string file = config_path().string();
  const char* argv[] = {"bsgen", "--config", file.c_str(), "generate"};
  try {
    app.parse(4, argv);
    // A config that parsed must describe itself again (what generate writes as config.toml).
    (void)app.config_to_str(true, false);
  } catch (const CLI::Error& e) {
    bsgen::fuzz::rejected(e);
  } catch (const bsgen::OptionError& e) {
    bsgen::fuzz::rejected(e);
  } catch (const bsgen::InputError& e) {
    bsgen::fuzz::rejected(e);
  }
  return 0;
}
