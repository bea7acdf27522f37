// libFuzzer target: the fort.14 reader, from memory. Any input must either throw bsgen::InputError or give a mesh
// that satisfies the OceanMesh invariants; another exception, a sanitizer report or a hang is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "bsgen/io/fort14.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bsgen::Diagnostics diag;
  try {
    const bsgen::OceanMesh mesh = bsgen::io::read_fort14("fuzz.14", text, diag);
    bsgen::fuzz::check_mesh(mesh);
  } catch (const bsgen::InputError& e) {
    bsgen::fuzz::rejected(e);
  }
  return 0;
}
