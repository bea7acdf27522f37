// libFuzzer target: the Gmsh .msh reader (2.2 and 4.1 ASCII), from memory, taking depth from z so that the z path is
// exercised too. Any input must throw bsgen::InputError or give a mesh with the OceanMesh invariants.

#include <cstddef>
#include <cstdint>
#include <string>

#include "bsgen/io/gmsh.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bsgen::Diagnostics diag;
  bsgen::io::GmshReadOptions opt;
  opt.use_z_as_depth = true;
  bsgen::io::GmshFileInfo info;
  try {
    const bsgen::OceanMesh mesh = bsgen::io::read_gmsh("fuzz.msh", text, opt, diag, &info);
    bsgen::fuzz::check_mesh(mesh);
    for (const auto& s : mesh.segments)
      bsgen::fuzz::require(s.source == bsgen::SegmentSource::PhysicalTag, "Gmsh segments come from physical tags");
  } catch (const bsgen::InputError& e) {
    bsgen::fuzz::rejected(e);
  }
  return 0;
}
