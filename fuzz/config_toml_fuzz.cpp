// libFuzzer target: CLI11's TOML config reader (CLI::ConfigTOML, the default config formatter) as `bsgen --config
// FILE generate` uses it, without the bsgen library. The fallback for config_fuzz, which registers the real options
// through bsgen_cli and so needs the whole instrumented library: here the main options and a `generate` subcommand
// carry options of the same names, types, expected counts and checks as apps/bsgen/generate_options.cpp (keep them in
// step), and the app is configured as main.cpp configures it (config option, unknown keys are errors). Each input is
// written to a private /dev/shm file and parsed; it must end in a CLI::Error or parse, and a parsed config must print
// back (config_to_str, what generate writes to OUT/config.toml).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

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

struct GenerateOptions {
  std::string mesh, out = "out", balance = "fragments", forcing;
  bool no_masks = false, stages = false, force = false, geographic = false, cartesian = false;
  int blocks = 0, u = 128, ranks = 1, remesh_iterations = 10, density_iterations = 10, fit_rounds = 3, passes = 4;
  double simplify_quality = 0.3, q_hat = 0.35, outside_factor = 4.0, slide_q_hat = 0.3, depth = 0.0;
  std::vector<double> zoom;
};

void add_generate(CLI::App& app, GenerateOptions& s) {
  auto* gen = app.add_subcommand("generate", "the whole pipeline");
  gen->add_option("mesh", s.mesh, "fort.14 or Gmsh .msh")->required();
  gen->add_option("-b,--blocks", s.blocks, "N_B")->required()->check(CLI::PositiveNumber);
  gen->add_option("-U,--block-elements", s.u, "U")->check(CLI::PositiveNumber);
  gen->add_flag("--no-masks", s.no_masks, "no masks");
  gen->add_option("-P,--ranks", s.ranks, "ranks")->check(CLI::PositiveNumber);
  gen->add_option("--balance", s.balance, "balance")->check(CLI::IsMember({"fragments", "active"}));
  gen->add_flag("--stages", s.stages, "stages");
  gen->add_option("--zoom", s.zoom, "zoom")->delimiter(',')->expected(4);
  gen->add_flag("--force", s.force, "force");
  gen->add_option("-o,--output", s.out, "output folder");
  gen->add_option("--forcing", s.forcing, "fort.15");
  gen->add_flag("--geographic", s.geographic, "lon/lat");
  gen->add_flag("--cartesian", s.cartesian, "metres");
  gen->add_option("--depth", s.depth, "default depth");
  gen->add_option("--simplify-min-quality", s.simplify_quality, "")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--remesh-max-iterations", s.remesh_iterations, "")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  gen->add_option("--q-hat", s.q_hat, "")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--outside-size-factor", s.outside_factor, "")->capture_default_str()->check(CLI::Range(1.0, 100.0));
  gen->add_option("--density-iterations", s.density_iterations, "")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  gen->add_option("--fit-rounds", s.fit_rounds, "")->capture_default_str()->check(CLI::NonNegativeNumber);
  gen->add_option("--slide-q-hat", s.slide_q_hat, "")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--partition-passes", s.passes, "")->capture_default_str()->check(CLI::NonNegativeNumber);
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  config_path() = base / ("bsgen-fuzz-config-toml-" + std::to_string(::getpid()) + ".toml");
  std::atexit(remove_config);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(config_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) bsgen::fuzz::violated("cannot write the fuzz config file");
  }
  CLI::App app{"bsgen"};
  app.require_subcommand(1);
  bool quiet = false, verbose = false;
  int threads = 0;
  app.add_flag("-q,--quiet", quiet, "print errors only");
  app.add_flag("-v,--verbose", verbose, "print every warning");
  app.add_option("--threads", threads, "worker threads")->check(CLI::PositiveNumber);
  app.set_config("--config", "", "TOML configuration file");
  app.allow_config_extras(CLI::config_extras_mode::error);
  GenerateOptions gen;
  add_generate(app, gen);
  const std::string file = config_path().string();
  const char* argv[] = {"bsgen", "--config", file.c_str(), "generate"};
  try {
    app.parse(4, argv);
    (void)app.config_to_str(true, false);
  } catch (const CLI::Error& e) {
    bsgen::fuzz::rejected(e);
  }
  return 0;
}
