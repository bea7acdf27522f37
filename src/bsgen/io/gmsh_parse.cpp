// The section structure of a Gmsh ASCII .msh file (formats 2.x and 4.1): $MeshFormat, $PhysicalNames, $Entities,
// $Nodes and $Elements, each checked against its counts and its $End marker; unknown sections are skipped.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bsgen/io/gmsh_detail.hpp"

namespace bsgen::io::detail {

namespace {

class GmshParser {
public:
  GmshParser(TextReader& r, GmshParsed& p, Diagnostics& diag) : r_(r), p_(p), diag_(diag) {}

  void run() {
    for (;;) {
      auto line = r_.next_line();
      if (!line) break;
      if (line->empty()) continue;
      if (line->front() != '$')
        r_.fail("expected a section header such as $Nodes, found '" + std::string(line->substr(0, 40)) + "'");
      const std::string name(line->substr(1));
      const std::size_t opened = r_.line_number();
      if (!p_.have_format && name != "MeshFormat")
        r_.fail("the file must start with $MeshFormat (found $" + name + ")");
      if (name == "MeshFormat") {
        mesh_format();
      } else if (name == "PhysicalNames") {
        physical_names();
      } else if (name == "Entities" && p_.major == 4) {
        entities();
      } else if (name == "PartitionedEntities") {
        r_.fail("partitioned .msh files are not supported; save the unpartitioned mesh");
      } else if (name == "Nodes") {
        if (p_.have_nodes) r_.fail("a second $Nodes section");
        p_.major == 4 ? nodes4() : nodes2();
        p_.have_nodes = true;
      } else if (name == "Elements") {
        if (!p_.have_nodes) r_.fail("$Elements before $Nodes");
        if (p_.have_elements) r_.fail("a second $Elements section");
        p_.major == 4 ? elements4() : elements2();
        p_.have_elements = true;
      } else if (name.rfind("End", 0) == 0) {
        r_.fail("'$" + name + "' without a matching opening section");
      } else {
        skip_section(name, opened);
        continue;
      }
      end_section(name, opened);
    }
    if (!p_.have_format) r_.fail("empty file: no $MeshFormat section");
    if (!p_.have_nodes) r_.fail("no $Nodes section");
    if (!p_.have_elements) r_.fail("no $Elements section");
  }

private:
  TextReader& r_;
  GmshParsed& p_;
  Diagnostics& diag_;

  // A data line inside a section: never a '$' line (that would mean the section ended early).
  std::vector<std::string_view> data(std::string_view what, std::size_t min_fields) {
    const auto line = r_.require_line(what);
    if (line.front() == '$')
      r_.fail("section ended early: expected " + std::string(what) + ", found '" + std::string(line.substr(0, 40)) +
              "'");
    auto f = TextReader::split(line);
    r_.require_fields(f, min_fields, what);
    return f;
  }

  long long count(std::string_view field, std::string_view what) {
    const long long n = r_.parse_int(field, what);
    if (n < 0) r_.fail(std::string(what) + " must not be negative");
    return n;
  }

  int to_int(std::string_view field, std::string_view what) {
    const long long v = r_.parse_int(field, what);
    if (v < INT32_MIN || v > INT32_MAX) r_.fail(std::string(what) + " out of range");
    return static_cast<int>(v);
  }

  void end_section(const std::string& name, std::size_t opened) {
    const std::string expected = "$End" + name;
    auto line = r_.next_line();
    while (line && line->empty())
      line = r_.next_line();
    if (!line)
      r_.fail("missing " + expected + " (section $" + name + " opened at line " + std::to_string(opened) + ")");
    if (*line != expected)
      r_.fail("expected " + expected + ", found '" + std::string(line->substr(0, 40)) + "' (the counts of section $" +
              name + " disagree with its contents)");
  }

  void skip_section(const std::string& name, std::size_t opened) {
    const std::string expected = "$End" + name;
    for (;;) {
      auto line = r_.next_line();
      if (!line)
        r_.fail("missing " + expected + " (section $" + name + " opened at line " + std::to_string(opened) + ")");
      if (*line == expected) return;
    }
  }

  void mesh_format() {
    auto f = data("mesh format (version file-type data-size)", 3);
    const long long type = r_.parse_int(f[1], "file type");
    if (type != 0) r_.fail("binary .msh is not supported; save as ASCII");
    p_.version = std::string(f[0]);
    const double v = r_.parse_double(f[0], "format version");
    if (v >= 2.0 && v < 3.0) {
      p_.major = 2;
    } else if (f[0] == "4.1") {
      p_.major = 4;
    } else {
      r_.fail("Gmsh format " + p_.version + " is not supported; save as version 4.1 or 2.2 ASCII");
    }
    p_.have_format = true;
  }

  void physical_names() {
    const long long n = count(data("number of physical names", 1)[0], "number of physical names");
    for (long long i = 0; i < n; ++i) {
      const auto line = r_.require_line("physical name");
      if (line.front() == '$')
        r_.fail("section ended after " + std::to_string(i) + " of " + std::to_string(n) + " physical names");
      auto f = TextReader::split(line);
      r_.require_fields(f, 3, "physical name (dimension tag \"name\")");
      const int dim = to_int(f[0], "physical dimension");
      const int tag = to_int(f[1], "physical tag");
      std::string name;
      const auto q1 = line.find('"');
      const auto q2 = line.rfind('"');
      if (q1 != std::string_view::npos && q2 > q1) {
        name = std::string(line.substr(q1 + 1, q2 - q1 - 1));
      } else {
        name = std::string(f[2]);
      }
      if (dim == 1) p_.line_names[tag] = name;
    }
  }

  void entities() {
    auto h = data("entity counts (points curves surfaces volumes)", 4);
    const long long n[4] = {count(h[0], "number of points"), count(h[1], "number of curves"),
                            count(h[2], "number of surfaces"), count(h[3], "number of volumes")};
    for (int dim = 0; dim < 4; ++dim) {
      const std::size_t phys_at = dim == 0 ? 4 : 7; // points: tag x y z; others: tag + bounding box
      for (long long i = 0; i < n[dim]; ++i) {
        auto f = data("entity", phys_at + 1);
        const int tag = to_int(f[0], "entity tag");
        for (std::size_t k = 1; k < phys_at; ++k)
          r_.parse_double(f[k], "entity coordinate");
        const long long np = count(f[phys_at], "number of physical tags");
        if (static_cast<long long>(f.size()) < static_cast<long long>(phys_at) + 1 + np)
          r_.fail("entity lists " + std::to_string(np) + " physical tags but the line is too short");
        std::vector<int> phys;
        for (long long k = 0; k < np; ++k) {
          const int t = to_int(f[phys_at + 1 + k], "physical tag");
          // Negative tags only carry an orientation; −INT_MIN has no int value.
          if (t == INT32_MIN) r_.fail("physical tag out of range");
          if (t != 0) phys.push_back(std::abs(t));
        }
        if (dim > 0) {
          const std::size_t nb_at = phys_at + 1 + static_cast<std::size_t>(np);
          if (f.size() <= nb_at) r_.fail("entity: missing the number of bounding entities");
          const long long nb = count(f[nb_at], "number of bounding entities");
          if (static_cast<long long>(f.size()) != static_cast<long long>(nb_at) + 1 + nb)
            r_.fail("entity lists " + std::to_string(nb) + " bounding entities but has " +
                    std::to_string(f.size() - nb_at - 1));
        } else if (f.size() != phys_at + 1 + static_cast<std::size_t>(np)) {
          r_.fail("point entity: unexpected fields after the physical tags");
        }
        p_.entity_physicals[{dim, tag}] = std::move(phys);
      }
    }
  }

  void add_node(long long tag, std::string_view xs, std::string_view ys, std::string_view zs) {
    if (tag <= 0) r_.fail("node tag must be positive, found " + std::to_string(tag));
    const Vec2 p{r_.parse_double(xs, "node x"), r_.parse_double(ys, "node y")};
    const double z = r_.parse_double(zs, "node z");
    const int index = static_cast<int>(p_.xy.size());
    if (!p_.node_index.emplace(tag, index).second) r_.fail("duplicate node tag " + std::to_string(tag));
    p_.xy.push_back(p);
    p_.z.push_back(z);
    p_.node_line.push_back(r_.line_number());
  }

  // Large counts in a corrupt header must not trigger a huge allocation before the data proves them.
  static std::size_t capped(long long n) { return static_cast<std::size_t>(std::min<long long>(n, 1 << 20)); }

  /// The counts of a 4.1 $Nodes or $Elements section: its header's block count and item total, and the items of the
  /// blocks read so far. `item` ("node", "element") names the items in messages.
  struct BlockCounts {
    std::string item;
    long long blocks = 0;
    long long total = 0;
    long long seen = 0;
  };

  BlockCounts block_header(const std::string& item) {
    auto h = data(item + " header (blocks " + item + "s min-tag max-tag)", 4);
    BlockCounts c;
    c.item = item;
    c.blocks = count(h[0], "number of " + item + " blocks");
    c.total = count(h[1], "number of " + item + "s");
    return c;
  }

  /// Counts a block of `m` items; fails when the blocks hold more than the header announces.
  void add_block(BlockCounts& c, long long m) {
    if (c.seen + m > c.total)
      r_.fail(c.item + " blocks hold more than the " + std::to_string(c.total) + " " + c.item +
              "s the header announces");
    c.seen += m;
  }

  /// Fails unless the blocks held exactly the items the header announces.
  void check_blocks(const BlockCounts& c) {
    if (c.seen != c.total)
      r_.fail(c.item + " blocks hold " + std::to_string(c.seen) + " " + c.item + "s, the header announces " +
              std::to_string(c.total));
  }

  void nodes2() {
    const long long n = count(data("number of nodes", 1)[0], "number of nodes");
    p_.xy.reserve(capped(n));
    for (long long i = 0; i < n; ++i) {
      auto f = data("node (tag x y z)", 4);
      if (f.size() != 4) r_.fail("node: expected 4 fields (tag x y z), found " + std::to_string(f.size()));
      add_node(r_.parse_int(f[0], "node tag"), f[1], f[2], f[3]);
    }
  }

  void nodes4() {
    BlockCounts counts = block_header("node");
    p_.xy.reserve(capped(counts.total));
    std::vector<long long> tags;
    for (long long b = 0; b < counts.blocks; ++b) {
      auto bh = data("node block header (dim entity parametric count)", 4);
      const long long dim = r_.parse_int(bh[0], "entity dimension");
      if (dim < 0 || dim > 3) r_.fail("entity dimension must be 0..3");
      const long long parametric = r_.parse_int(bh[2], "parametric flag");
      if (parametric != 0 && parametric != 1) r_.fail("parametric flag must be 0 or 1");
      const long long m = count(bh[3], "number of nodes in block");
      add_block(counts, m);
      tags.clear();
      tags.reserve(capped(m));
      for (long long i = 0; i < m; ++i) {
        auto f = data("node tag", 1);
        if (f.size() != 1) r_.fail("node tag line: expected 1 field, found " + std::to_string(f.size()));
        tags.push_back(r_.parse_int(f[0], "node tag"));
      }
      const std::size_t want = 3 + (parametric ? static_cast<std::size_t>(dim) : 0);
      for (long long i = 0; i < m; ++i) {
        auto f = data("node coordinates", want);
        if (f.size() != want)
          r_.fail("node coordinates: expected " + std::to_string(want) + " fields, found " + std::to_string(f.size()));
        for (std::size_t k = 3; k < want; ++k)
          r_.parse_double(f[k], "node parametric coordinate");
        add_node(tags[static_cast<std::size_t>(i)], f[0], f[1], f[2]);
      }
    }
    check_blocks(counts);
  }

  void elements2() {
    const long long n = count(data("number of elements", 1)[0], "number of elements");
    p_.tris.reserve(capped(n));
    const std::vector<int> none;
    std::vector<int> phys(1);
    for (long long i = 0; i < n; ++i) {
      auto f = data("element (number type ntags tags... nodes...)", 3);
      r_.parse_int(f[0], "element number");
      const long long type = r_.parse_int(f[1], "element type");
      const long long ntags = count(f[2], "number of tags");
      if (static_cast<long long>(f.size()) < 3 + ntags) r_.fail("element: fewer tags than announced");
      int physical = 0, entity = 0;
      for (long long k = 0; k < ntags; ++k) {
        const int t = to_int(f[3 + k], "element tag");
        if (k == 0) physical = t;
        if (k == 1) entity = t;
      }
      phys[0] = physical;
      add_gmsh_element(r_, p_, diag_, type, f, static_cast<std::size_t>(3 + ntags), physical != 0 ? phys : none,
                       entity);
    }
  }

  void elements4() {
    BlockCounts counts = block_header("element");
    p_.tris.reserve(capped(counts.total));
    const std::vector<int> none;
    for (long long b = 0; b < counts.blocks; ++b) {
      auto bh = data("element block header (dim entity type count)", 4);
      const int dim = to_int(bh[0], "entity dimension");
      const int entity = to_int(bh[1], "entity tag");
      const long long type = r_.parse_int(bh[2], "element type");
      const long long m = count(bh[3], "number of elements in block");
      add_block(counts, m);
      auto it = p_.entity_physicals.find({dim, entity});
      const std::vector<int>& phys = it != p_.entity_physicals.end() ? it->second : none;
      for (long long i = 0; i < m; ++i) {
        auto f = data("element (tag nodes...)", 2);
        r_.parse_int(f[0], "element tag");
        add_gmsh_element(r_, p_, diag_, type, f, 1, phys, entity);
      }
    }
    check_blocks(counts);
  }
};

} // namespace

GmshParsed parse_gmsh_sections(TextReader& r, Diagnostics& diag) {
  GmshParsed p;
  GmshParser(r, p, diag).run();
  return p;
}

} // namespace bsgen::io::detail
