// Every real-world input quirk in one lon/lat fort.14: `bsgen check` lists them, `bsgen convert` writes the repaired
// mesh, `bsgen generate` runs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bsgen/core/error.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/fort14.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/mesh/mesh_parts.hpp"
#include "bsgen/mesh/mesh_projection.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/component_blocks.hpp"
#include "bsgen/report/mesh_check.hpp"
#include "bsgen/report/utf8.hpp"
#include "grid14_text.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

// ---------------------------------------------------------------------------------------------------------------
// All quirks in one file: `bsgen check` lists them, `bsgen convert` writes the repaired mesh, `bsgen generate` runs.

/// A Bering-Sea-like lon/lat mesh across the 180° meridian with a second, separate body west of it, carrying every
/// quirk at once: clockwise elements, unused nodes, overland (negative) depths, repeated boundary nodes, a land list
/// against the orientation, a loop closed by repeating its first node, wrong NETA and NVEL totals, an internal barrier
/// with its pairs and values, an external barrier, a river. Element lines are 2 + NP + k; `lines` gets the nodes'.
struct Everything {
  test::Grid14 main, small;
  std::vector<std::string> text;
  int hole_r = 3, hole_c = 6;
  Everything() {
    main.nx = 12, main.ny = 8, main.x0 = 179.87, main.y0 = 60.0, main.h = 0.02;
    main.build();
    small.nx = small.ny = 4, small.x0 = 179.0, small.y0 = 60.05, small.h = 0.02;
    small.id_offset = (main.nx + 1) * (main.ny + 1);
    small.build();
    test::to_minus180(main);
    // Overland nodes on the top row of the main body.
    for (int c = 0; c <= 3; ++c) {
      auto& line = main.nodes[static_cast<std::size_t>(main.id(main.ny, c) - 1)];
      line = line.substr(0, line.rfind(' ')) + " -0.75";
    }
    // The hole (cell hole_r, hole_c): its two triangles left out.
    const std::size_t cell = static_cast<std::size_t>(hole_r * main.nx + hole_c);
    main.elements.erase(main.elements.begin() + static_cast<long>(2 * cell),
                        main.elements.begin() + static_cast<long>(2 * cell + 2));
    std::vector<std::string> elements = main.elements;
    elements.insert(elements.end(), small.elements.begin(), small.elements.end());
    for (std::size_t e = 0; e < elements.size(); ++e) {
      std::istringstream in(elements[e]);
      std::string id, three, a, b, c;
      in >> id >> three >> a >> b >> c;
      // Elements 5 and 17 clockwise.
      elements[e] = std::to_string(e + 1) + " 3 " + a + " " + (e == 4 || e == 16 ? c + " " + b : b + " " + c);
    }
    std::vector<std::string> nodes = main.nodes;
    nodes.insert(nodes.end(), small.nodes.begin(), small.nodes.end());
    // Two nodes no element uses.
    const int unused = small.id_offset + (small.nx + 1) * (small.ny + 1) + 1;
    nodes.push_back(std::to_string(unused) + " 179.5 61.5 12");
    nodes.push_back(std::to_string(unused + 1) + " 179.6 61.5 12");
    text = {"everything at once", std::to_string(elements.size()) + " " + std::to_string(nodes.size())};
    text.insert(text.end(), nodes.begin(), nodes.end());
    text.insert(text.end(), elements.begin(), elements.end());
    auto id = [](const test::Grid14& g, int r, int c) { return std::to_string(g.id(r, c)); };
    // Open boundary: the main body's bottom row, node (0, 3) repeated; NETA says 99.
    text.push_back("1 ! NOPE");
    text.push_back("99 ! NETA (wrong)");
    text.push_back(std::to_string(main.nx + 2));
    for (int c = 0; c <= main.nx; ++c) {
      text.push_back(id(main, 0, c));
      if (c == 3) text.push_back(id(main, 0, c));
    }
    // Land boundaries; NVEL says 7.
    text.push_back("5 ! NBOU");
    text.push_back("7 ! NVEL (wrong)");
    // 1. The mainland from (0, 0) up the left side, along the top and down to (0, nx): land on the left (reversed),
    //    with (ny, 5) repeated.
    std::vector<std::string> land;
    for (int r = 0; r <= main.ny; ++r)
      land.push_back(id(main, r, 0));
    for (int c = 1; c <= main.nx; ++c) {
      land.push_back(id(main, main.ny, c));
      if (c == 5) land.push_back(id(main, main.ny, c));
    }
    for (int r = main.ny - 1; r >= 0; --r)
      land.push_back(id(main, r, main.nx));
    // Split it: the right side (ny..0 at column nx) becomes an external barrier (IBTYPE 3) and a river (IBTYPE 22).
    const std::size_t right = land.size() - static_cast<std::size_t>(main.ny);
    std::vector<std::string> mainland(land.begin(), land.begin() + static_cast<long>(right));
    text.push_back(std::to_string(mainland.size()) + " 20");
    text.insert(text.end(), mainland.begin(), mainland.end());
    // 2. External barrier: (ny, nx) down to (4, nx)... listed with the land on the right: upwards (4, nx) → (ny, nx).
    text.push_back(std::to_string(main.ny - 4 + 1) + " 3");
    for (int r = 4; r <= main.ny; ++r)
      text.push_back(id(main, r, main.nx) + " 1.25 0.9");
    // 3. River from (0, nx) up to (4, nx).
    text.push_back("5 22");
    for (int r = 0; r <= 4; ++r)
      text.push_back(id(main, r, main.nx));
    // 4. Internal barrier round the hole: front (r, c+1) → (r, c), paired with (r+1, c+1) → (r+1, c).
    text.push_back("2 24");
    text.push_back(id(main, hole_r, hole_c + 1) + " " + id(main, hole_r + 1, hole_c + 1) + " 0.5 1.0 1.0");
    text.push_back(id(main, hole_r, hole_c) + " " + id(main, hole_r + 1, hole_c) + " 0.5 1.0 1.0");
    // 5. The small body: a loop closed by repeating its first node.
    const auto ring = small.ring();
    text.push_back(std::to_string(ring.size() + 1) + " 0");
    for (int v : ring)
      text.push_back(std::to_string(v));
    text.push_back(std::to_string(ring.front()));
  }
};

TEST(AllQuirks, CheckListsEveryQuirkWithItsLine) {
  const Everything e;
  test::TempDir dir;
  const auto path = dir / "everything.14";
  test::write_file(path, test::join_lines(e.text));
  io::LoadOptions lo;
  lo.auto_forcing = false;
  const InputCheck c = check_input(path.string(), lo);
  ASSERT_TRUE(c.readable) << c.error;
  for (const char* code :
       {"boundary.duplicate_node", "header.total_mismatch", "boundary.reversed_list", "boundary.closed_by_repeat",
        "mesh.clockwise_element", "mesh.unused_node", "mesh.negative_depth", "coordinates.crosses_seam"})
    EXPECT_TRUE(c.finding_counts.count(code)) << code;
  EXPECT_EQ(c.finding_counts.at("boundary.duplicate_node"), 2u);
  EXPECT_EQ(c.finding_counts.at("header.total_mismatch"), 2u);
  EXPECT_EQ(c.finding_counts.at("mesh.clockwise_element"), 2u);
  EXPECT_EQ(c.finding_counts.at("mesh.unused_node"), 2u);
  EXPECT_EQ(c.finding_counts.at("mesh.negative_depth"), 4u);
  // Each finding names the line the test wrote it on.
  const std::size_t np = static_cast<std::size_t>(std::stoul(e.text[1].substr(e.text[1].find(' ') + 1)));
  std::set<std::size_t> clockwise;
  for (const Finding& f : c.findings)
    if (f.code == "mesh.clockwise_element") clockwise.insert(f.line);
  EXPECT_EQ(clockwise, (std::set<std::size_t>{2 + np + 5, 2 + np + 17}));
  for (const Finding& f : c.findings)
    if (f.code == "boundary.duplicate_node") {
      ASSERT_GT(f.line, 1u);
      EXPECT_EQ(e.text[f.line - 1], e.text[f.line - 2]) << f.line; // the repeated line equals the one before it
    }
  // The modeller's checks: the grid's two corners in one element each, per body, are boundary nodes of valence 1.
  bool valence = false;
  for (const InputCheckResult& r : c.checks)
    if (r.code == "boundary.low_valence_node") {
      valence = true;
      EXPECT_GE(r.count, 4u);
    }
  EXPECT_TRUE(valence);
  // JSON carries the same.
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["readable"], true);
  EXPECT_EQ(j["finding_counts"]["mesh.unused_node"], 2);
}

TEST(AllQuirks, CheckConvertAndGenerateThroughTheCli) {
  const Everything e;
  test::TempDir dir;
  const auto path = dir / "everything.14";
  test::write_file(path, test::join_lines(e.text));
  const std::string bsgen = test::cli_path();
  std::string out;
  // check: text and JSON, exit 0 (readable after the repairs it lists).
  ASSERT_EQ(test::run_command(bsgen + " check " + path.string(), &out), 0) << out;
  EXPECT_NE(out.find("everything.14:"), std::string::npos) << out;
  EXPECT_NE(out.find("result: readable"), std::string::npos) << out;
  ASSERT_EQ(test::run_command(bsgen + " check --json " + path.string() + " 2>/dev/null", &out), 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["finding_counts"]["boundary.reversed_list"], 1);
  // info counts the warnings.
  ASSERT_EQ(test::run_command(bsgen + " info --json " + path.string() + " 2>/dev/null", &out), 0) << out;
  const nlohmann::json info = nlohmann::json::parse(out);
  EXPECT_EQ(info["warning_counts"]["mesh.clockwise_element"], 2);
  EXPECT_EQ(info["components"], 2);
  EXPECT_EQ(info["coordinates"]["crosses_seam"], true);
  // convert writes the repaired mesh: read back, it has no warning left and the same model.
  const auto repaired = dir / "repaired.14";
  ASSERT_EQ(test::run_command(bsgen + " -q convert " + path.string() + " -o " + repaired.string(), &out), 0) << out;
  Diagnostics d1, d2;
  const OceanMesh m1 = io::read_fort14(path.string(), d1), m2 = io::read_fort14(repaired.string(), d2);
  EXPECT_TRUE(d2.warnings.empty()) << d2.warnings.front();
  EXPECT_EQ(m1.xy, m2.xy);
  EXPECT_EQ(m1.depth, m2.depth);
  EXPECT_EQ(m1.triangles, m2.triangles);
  ASSERT_EQ(m1.segments.size(), m2.segments.size());
  for (std::size_t s = 0; s < m1.segments.size(); ++s) {
    EXPECT_EQ(m1.segments[s].nodes, m2.segments[s].nodes) << s;
    EXPECT_EQ(m1.segments[s].paired, m2.segments[s].paired) << s;
    EXPECT_EQ(m1.segments[s].extra, m2.segments[s].extra) << s;
  }
  // generate: exactly N_B blocks shared between the two bodies, the choice in report.json; grid.14 keeps −180…180.
  const auto grid = dir / "grid";
  ASSERT_EQ(test::run_command(bsgen + " -q generate " + path.string() + " --blocks 12 -U 32 -o " + grid.string(), &out),
            0)
      << out;
  const nlohmann::json rep = nlohmann::json::parse(test::read_text_file(grid / "report.json"));
  EXPECT_EQ(rep["blocks"], 12);
  EXPECT_EQ(rep["components"]["count"], 2);
  EXPECT_EQ(rep["components"]["mode"], "shared_by_area");
  EXPECT_EQ(rep["components"]["bodies"][0]["blocks"].get<int>() + rep["components"]["bodies"][1]["blocks"].get<int>(),
            12);
  // 95 cells against 16 of (nearly) the same area: 12 · 95/111 = 10.3 blocks and 1.7, by the largest remainder 10
  // and 2.
  EXPECT_EQ(rep["components"]["bodies"][0]["blocks"], 10);
  EXPECT_EQ(rep["components"]["bodies"][1]["blocks"], 2);
  EXPECT_EQ(rep["quality"]["inverted_all"], 0);
  // The node lines of grid.14 as written (the reader would continue them across the meridian again).
  const auto g14 = test::split_lines(test::read_text_file(grid / "grid.14"));
  const std::size_t np14 = std::stoul(g14.at(1).substr(g14.at(1).find(' ') + 1));
  bool east = false, west = false;
  for (std::size_t i = 2; i < 2 + np14; ++i) {
    std::istringstream in(g14.at(i));
    long long id;
    double x;
    in >> id >> x;
    EXPECT_GE(x, -180.0);
    EXPECT_LT(x, 180.0);
    east |= x < -179.0;
    west |= x > 179.0;
  }
  EXPECT_TRUE(east && west) << "the grid crosses the 180° meridian";
  // Only the largest body.
  const auto big = dir / "big";
  ASSERT_EQ(test::run_command(bsgen + " -q generate " + path.string() + " --blocks 12 -U 32 --component largest -o " +
                                  big.string(),
                              &out),
            0)
      << out;
  const nlohmann::json rb = nlohmann::json::parse(test::read_text_file(big / "report.json"));
  EXPECT_EQ(rb["components"]["mode"], "largest");
  EXPECT_EQ(rb["components"]["bodies"][1]["blocks"], 0);
  // A really broken file: exit 2, file:line, no output.
  auto broken = e.text;
  broken[2 + 3] = broken[2 + 2]; // node 4's line repeats node 3's id
  test::write_file(dir / "broken.14", test::join_lines(broken));
  EXPECT_EQ(test::run_command(bsgen + " check " + (dir / "broken.14").string(), &out), 2);
  EXPECT_NE(out.find("broken.14:"), std::string::npos) << out;
  EXPECT_EQ(test::run_command(bsgen + " -q generate " + (dir / "broken.14").string() + " --blocks 12 -o " +
                                  (dir / "none").string(),
                              &out),
            2);
  EXPECT_NE(out.find("broken.14:"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "none" / "grid.14"));
}

} // namespace
} // namespace bsgen
