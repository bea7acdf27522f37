// Replays the inputs of the libFuzzer targets (fuzz/*_fuzz.cpp) through the normal build: every input that once made
// a target crash, hang, leak or trip a sanitizer (tests/data/fuzz_regressions/<target>/) and every seed of its corpus
// (fuzz/corpus/<target>/) must either be rejected with bsgen::InputError naming the file, or read into data that
// satisfies the reader's contract. Anything else (another exception, a crash) fails the test.

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "bsgen/io/fort14.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/report/mesh_info.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

namespace fs = std::filesystem;
using test::read_text_file;

const fs::path kSourceRoot = fs::path(__FILE__).parent_path().parent_path();

/// The regression inputs and the seeds of one fuzz target, sorted by path.
std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const fs::path& dir :
       {kSourceRoot / "tests/data/fuzz_regressions" / target, kSourceRoot / "fuzz/corpus" / target}) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The OceanMesh invariants (ocean_mesh.hpp) that a reader promises.
void expect_mesh_invariants(const OceanMesh& m) {
  const std::size_t nn = m.num_nodes();
  EXPECT_FALSE(m.triangles.empty());
  EXPECT_TRUE(m.depth.empty() || m.depth.size() == nn);
  std::vector<char> used(nn, 0);
  for (const auto& t : m.triangles) {
    for (int v : t)
      ASSERT_TRUE(v >= 0 && static_cast<std::size_t>(v) < nn);
    EXPECT_GT(orient2d(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]]), 0.0);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << "every node is used";
  for (const auto& s : m.segments)
    for (int v : s.nodes)
      EXPECT_TRUE(v >= 0 && static_cast<std::size_t>(v) < nn);
}

/// Runs `read` on every input of `target`; an InputError must name the input ("name:line: ..." or "name: ...").
template <class Read> std::size_t replay(const std::string& target, const std::string& name, Read read) {
  const auto files = inputs(target);
  std::size_t parsed = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::string text = read_text_file(f);
    try {
      read(text);
      ++parsed;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), name) << e.what();
      EXPECT_FALSE(e.message().empty());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
  return parsed;
}

TEST(FuzzRegression, Fort14InputsThrowInputErrorOrParse) {
  const std::size_t parsed = replay("fort14", "fuzz.14", [](const std::string& text) {
    Diagnostics d;
    expect_mesh_invariants(io::read_fort14("fuzz.14", text, d));
  });
  EXPECT_GE(parsed, 1u) << "the seed corpus holds valid meshes";
}

TEST(FuzzRegression, Fort15InputsThrowInputErrorOrParse) {
  replay("fort15", "fuzz.15", [](const std::string& text) {
    Diagnostics d;
    const io::Fort15 f = io::read_fort15_text("fuzz.15", text, d);
    EXPECT_LE(f.tail_begin, f.lines.size());
    for (const auto& c : f.boundary_forcing)
      EXPECT_EQ(c.amplitude.size(), c.phase_deg.size());
  });
}

TEST(FuzzRegression, Fort17InputsThrowInputErrorOrParse) {
  replay("fort17", "fuzz.17", [](const std::string& text) {
    Diagnostics d;
    const io::Fort17 f = io::read_fort17_text("fuzz.17", text, d);
    for (const auto& t : f.element_edges)
      for (int e : t)
        EXPECT_TRUE(e >= 0 && static_cast<std::size_t>(e) < f.edges.size());
    for (const auto& c : f.constituents)
      EXPECT_EQ(c.emo.size(), f.sea.size());
  });
}

TEST(FuzzRegression, GmshInputsThrowInputErrorOrParse) {
  replay("gmsh", "fuzz.msh", [](const std::string& text) {
    Diagnostics d;
    io::GmshReadOptions opt;
    opt.use_z_as_depth = true; // as gmsh_fuzz
    expect_mesh_invariants(io::read_gmsh("fuzz.msh", text, opt, d));
  });
}

/// As mesh_pipeline_fuzz: the part after the line `marker`, cut off `text`.
std::optional<std::string> split_part(std::string& text, const std::string& marker) {
  const auto at = text.find("\n" + marker);
  if (at == std::string::npos) return std::nullopt;
  std::string rest = text.substr(at + marker.size() + 1);
  if (!rest.empty() && rest.front() == '\n') rest.erase(0, 1);
  text.resize(at + 1);
  return rest;
}

TEST(FuzzRegression, MeshPipelineInputsThrowInputErrorOrRoundTrip) {
  for (const auto& f : inputs("mesh_pipeline")) {
    SCOPED_TRACE(f.string());
    std::string text = read_text_file(f);
    const auto f17 = split_part(text, "@@fort.17");
    const auto f15 = split_part(text, "@@fort.15");
    test::TempDir dir;
    const fs::path mesh = dir / (text.rfind("$MeshFormat", 0) == 0 ? "mesh.msh" : "mesh.14");
    test::write_file(mesh, text);
    if (f15) test::write_file(dir / "mesh.15", *f15);
    if (f17) test::write_file(dir / "mesh.17", *f17);
    try {
      Diagnostics d;
      const io::LoadedMesh lm = io::load_mesh(mesh.string(), {}, d);
      expect_mesh_invariants(lm.input);
      const MeshInfo info = compute_mesh_info(lm, d);
      EXPECT_EQ(info.triangles, lm.input.num_triangles());
      EXPECT_FALSE(to_json(info).dump().empty());
      io::write_fort14(lm.input, (dir / "again.14").string());
      const OceanMesh back = io::read_fort14((dir / "again.14").string(), d);
      EXPECT_EQ(back.triangles, lm.input.triangles);
      ASSERT_EQ(back.xy.size(), lm.input.xy.size());
      for (std::size_t i = 0; i < back.xy.size(); ++i)
        EXPECT_TRUE(back.xy[i].x == lm.input.xy[i].x && back.xy[i].y == lm.input.xy[i].y);
    } catch (const InputError& e) {
      EXPECT_FALSE(e.message().empty());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

// The config target drives the real option parsing, so its inputs go through the CLI: a bad config is a clear error
// (exit 2), never a crash or an internal error (exit 1).
TEST(FuzzRegression, ConfigInputsFailCleanlyInTheCli) {
  for (const auto& f : inputs("config")) {
    SCOPED_TRACE(f.string());
    test::TempDir dir;
    const std::string cmd =
        "cd '" + dir.path().string() + "' && '" + test::cli_path() + "' --config '" + f.string() + "' generate";
    std::string output;
    const int rc = test::run_command(cmd, &output);
    EXPECT_TRUE(rc == 0 || rc == 2) << "exit " << rc << ": " << output;
  }
}

} // namespace
} // namespace bsgen
