// libFuzzer target: what `bsgen info` and `bsgen convert` do with a user's files, end to end. The input is a mesh
// (fort.14, or Gmsh when it starts with $MeshFormat), optionally followed by a line "@@fort.15" and a fort.15, and by a
// line "@@fort.17" and a fort.17. The parts are written once per input beside each other in a private /dev/shm folder
// (load_mesh finds the .15/.17 by name, as it does for real files), then: load_mesh (reader, validation, fort.17
// overrides, lon/lat detection, projection) → compute_mesh_info → its JSON and text → write_fort14 → read_fort14,
// which must give back the same nodes, depths and triangles bit for bit. Bad input must throw bsgen::InputError.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

#include "bsgen/io/fort14.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/report/mesh_info.hpp"
#include "fuzz_support.hpp"

namespace {

namespace fs = std::filesystem;

fs::path& work_dir() {
  static fs::path dir;
  return dir;
}

void remove_work_dir() {
  std::error_code ec;
  fs::remove_all(work_dir(), ec);
}

void write_part(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) bsgen::fuzz::violated("cannot write the fuzz work file");
}

/// Splits off the part after the line `marker` (the marker line itself is dropped); returns it and shortens `text`.
std::optional<std::string_view> split_part(std::string_view& text, std::string_view marker) {
  const std::string needle = "\n" + std::string(marker);
  const auto at = text.find(needle);
  if (at == std::string_view::npos) return std::nullopt;
  std::string_view rest = text.substr(at + needle.size());
  if (!rest.empty() && rest.front() == '\n') rest.remove_prefix(1);
  text = text.substr(0, at + 1);
  return rest;
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  work_dir() = base / ("bsgen-fuzz-pipeline-" + std::to_string(::getpid()));
  fs::create_directories(work_dir());
  std::atexit(remove_work_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  // The later part first: the fort.15 part ends where the fort.17 marker starts.
  const auto f17 = split_part(text, "@@fort.17");
  const auto f15 = split_part(text, "@@fort.15");
  const bool gmsh = text.rfind("$MeshFormat", 0) == 0;

  const fs::path dir = work_dir();
  const fs::path mesh_path = dir / (gmsh ? "mesh.msh" : "mesh.14");
  std::error_code ec;
  for (const char* name : {"mesh.14", "mesh.msh", "mesh.15", "mesh.17", "again.14"})
    fs::remove(dir / name, ec);
  write_part(mesh_path, text);
  if (f15) write_part(dir / "mesh.15", *f15);
  if (f17) write_part(dir / "mesh.17", *f17);

  bsgen::Diagnostics diag;
  try {
    const bsgen::io::LoadedMesh lm = bsgen::io::load_mesh(mesh_path.string(), {}, diag);
    bsgen::fuzz::check_mesh(lm.input);
    bsgen::fuzz::check_mesh(lm.metric);
    bsgen::fuzz::require(lm.input.num_nodes() == lm.metric.num_nodes(), "metric mesh has the input's nodes");
    const bsgen::MeshInfo info = bsgen::compute_mesh_info(lm, diag);
    bsgen::fuzz::require(info.nodes == lm.input.num_nodes() && info.triangles == lm.input.num_triangles(),
                         "info counts the mesh");
    (void)bsgen::to_json(info).dump();
    (void)bsgen::to_text(info);

    const fs::path again = dir / "again.14";
    bsgen::io::write_fort14(lm.input, again.string());
    bsgen::Diagnostics diag2;
    const bsgen::OceanMesh back = bsgen::io::read_fort14(again.string(), diag2);
    bsgen::fuzz::require(back.xy.size() == lm.input.xy.size(), "round trip keeps the node count");
    for (std::size_t i = 0; i < back.xy.size(); ++i)
      bsgen::fuzz::require(back.xy[i].x == lm.input.xy[i].x && back.xy[i].y == lm.input.xy[i].y,
                           "round trip keeps coordinates bit for bit");
    if (!lm.input.depth.empty())
      for (std::size_t i = 0; i < back.depth.size(); ++i)
        bsgen::fuzz::require(back.depth[i] == lm.input.depth[i], "round trip keeps depths bit for bit");
    bsgen::fuzz::require(back.triangles == lm.input.triangles, "round trip keeps the triangles");
  } catch (const bsgen::InputError& e) {
    bsgen::fuzz::rejected(e);
  }
  return 0;
}
