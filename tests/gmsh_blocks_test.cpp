// quads.msh: the block boundary in the input's physical groups, the block depth as node data.

#include "bsgen/output/gmsh_blocks.hpp"

#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>

#include <fmt/format.h>

#include "bsgen/examples/example_domains.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "test_support.hpp"

namespace bsgen {
namespace {

TEST(GmshBlocks, BoundaryLinesKeepTheInputsPhysicalGroups) {
  // The archipelago as a Gmsh input would come: open sea in tag 7 "ocean", every coast in tag 9 (no name).
  OceanMesh input = make_example({"archipelago", 4500.0, 1});
  for (auto& s : input.segments) {
    s.source = SegmentSource::PhysicalTag;
    s.code = s.kind == BoundaryKind::OpenSea ? 7 : 9;
    s.name = s.kind == BoundaryKind::OpenSea ? "ocean" : "";
  }
  Options o;
  o.blocks = 30;
  const BlockStructure bs = build_block_structure(input, o);
  std::vector<output::BlockLineGroup> groups;
  const std::vector<int> group = output::block_line_groups(bs.quads, input, groups);
  ASSERT_EQ(group.size(), bs.quads.boundary.size());
  std::map<int, std::string> names;
  for (const auto& g : groups)
    names[g.tag] = g.name;
  // The nameless coast tag is named after its segments (land before island).
  EXPECT_EQ(names, (std::map<int, std::string>{{7, "ocean"}, {9, "land"}}));
  for (std::size_t i = 0; i < group.size(); ++i)
    EXPECT_EQ(group[i], bs.quads.boundary[i].kind == BoundaryKind::OpenSea ? 7 : 9) << i;

  test::TempDir dir;
  const std::string path = (dir / "quads.msh").string();
  output::write_blocks_msh(path, bs.quads, bs.quads.xy, group, groups);
  const std::string text = test::read_text_file(path);
  EXPECT_NE(text.find("1 7 \"ocean\"\n"), std::string::npos);
  EXPECT_NE(text.find("1 9 \"land\"\n"), std::string::npos);
  EXPECT_NE(text.find("2 1 \"blocks\"\n"), std::string::npos);
  // Every boundary side once as a line element, every quad once, the depth of every node.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(\$Elements\n(\d+) (\d+) )")));
  EXPECT_EQ(std::stoul(m[2]), bs.quads.boundary.size() + bs.quads.quads.size());
  const auto at = text.find("$NodeData\n1\n\"depth\"\n1\n0\n3\n0\n1\n" + std::to_string(bs.quads.num_nodes()) + "\n");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NE(text.find("1 " + fmt::format("{}", bs.quads.depth[0]), at), std::string::npos);

  // fort.14 input (no physical tags): one group per kind, as write_gmsh41 names them.
  OceanMesh f14 = make_example({"archipelago", 4500.0, 1});
  const std::vector<int> kinds = output::block_line_groups(bs.quads, f14, groups);
  std::set<int> tags(kinds.begin(), kinds.end());
  for (const int t : tags)
    EXPECT_TRUE(t == 1001 || t == 1002 || t == 1003) << t;
  EXPECT_TRUE(tags.count(1001) && tags.count(1002));
}

} // namespace
} // namespace bsgen
