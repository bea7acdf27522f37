// Writing Gmsh 4.1 ASCII meshes: polygons (triangles and quadrangles) in one surface entity, and the boundary
// segments of an OceanMesh as curve entities with physical groups that read_gmsh maps back to their kinds.
#include <algorithm>
#include <array>
#include <charconv>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bsgen/io/atomic_file.hpp"
#include "bsgen/io/gmsh.hpp"

namespace bsgen::io {

namespace {

class Out {
public:
  explicit Out(AtomicFile& f) : f_(f) { buf_.reserve(1 << 16); }
  ~Out() = default;
  Out& operator<<(std::string_view s) {
    buf_ += s;
    spill();
    return *this;
  }
  Out& operator<<(char c) {
    buf_ += c;
    return *this;
  }
  Out& operator<<(long long v) {
    char tmp[32];
    auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, res.ptr);
    return *this;
  }
  Out& operator<<(int v) { return *this << static_cast<long long>(v); }
  Out& operator<<(std::size_t v) { return *this << static_cast<long long>(v); }
  // Shortest representation that reads back to the same double.
  Out& operator<<(double v) {
    char tmp[64];
    auto res = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, res.ptr);
    return *this;
  }
  void flush() {
    f_.write(buf_);
    buf_.clear();
  }

private:
  void spill() {
    if (buf_.size() > (1 << 16) - 256) flush();
  }
  AtomicFile& f_;
  std::string buf_;
};

struct CurveOut {
  int physical = 0;
  std::vector<std::array<int, 2>> edges;
};

void write_impl(const std::string& path, const std::vector<Vec2>& xy, const std::vector<double>& z,
                const std::vector<std::vector<int>>& polygons, const std::vector<CurveOut>& curves,
                const std::map<int, std::string>& line_names, bool surface_physical) {
  const std::size_t n = xy.size();
  if (!z.empty() && z.size() != n) throw std::invalid_argument("write_gmsh41: z must be empty or one value per node");
  std::size_t ntri = 0, nquad = 0;
  for (const auto& poly : polygons) {
    if (poly.size() == 3) {
      ++ntri;
    } else if (poly.size() == 4) {
      ++nquad;
    } else {
      throw std::invalid_argument("write_gmsh41: polygons must have 3 or 4 nodes, found " +
                                  std::to_string(poly.size()));
    }
    for (int v : poly)
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        throw std::invalid_argument("write_gmsh41: node index " + std::to_string(v) + " out of range");
  }
  auto zval = [&](std::size_t i) { return z.empty() ? 0.0 : z[i]; };
  BBox box;
  double zlo = 0.0, zhi = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    box.add(xy[i]);
    zlo = std::min(zlo, zval(i));
    zhi = std::max(zhi, zval(i));
  }
  if (box.empty()) box.add({0.0, 0.0});

  AtomicFile file(path);
  Out out(file);
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  if (!line_names.empty() || surface_physical) {
    out << "$PhysicalNames\n" << line_names.size() + (surface_physical ? 1 : 0) << '\n';
    for (const auto& [tag, name] : line_names)
      out << "1 " << tag << " \"" << name << "\"\n";
    if (surface_physical) out << "2 1 \"domain\"\n";
    out << "$EndPhysicalNames\n";
  }
  out << "$Entities\n0 " << curves.size() << " 1 0\n";
  auto bbox = [&](const BBox& b) {
    out << b.lo.x << ' ' << b.lo.y << ' ' << zlo << ' ' << b.hi.x << ' ' << b.hi.y << ' ' << zhi;
  };
  for (std::size_t c = 0; c < curves.size(); ++c) {
    BBox cb;
    for (const auto& e : curves[c].edges) {
      cb.add(xy[e[0]]);
      cb.add(xy[e[1]]);
    }
    if (cb.empty()) cb = box;
    out << c + 1 << ' ';
    bbox(cb);
    out << " 1 " << curves[c].physical << " 0\n";
  }
  out << "1 ";
  bbox(box);
  out << (surface_physical ? " 1 1 " : " 0 ") << curves.size();
  for (std::size_t c = 0; c < curves.size(); ++c)
    out << ' ' << c + 1;
  out << "\n$EndEntities\n";

  out << "$Nodes\n1 " << n << " " << (n ? 1 : 0) << ' ' << n << "\n2 1 0 " << n << '\n';
  for (std::size_t i = 0; i < n; ++i)
    out << i + 1 << '\n';
  for (std::size_t i = 0; i < n; ++i)
    out << xy[i].x << ' ' << xy[i].y << ' ' << zval(i) << '\n';
  out << "$EndNodes\n";

  std::size_t nlines = 0;
  for (const auto& c : curves)
    nlines += c.edges.size();
  const std::size_t total = ntri + nquad + nlines;
  const std::size_t blocks = curves.size() + (ntri ? 1 : 0) + (nquad ? 1 : 0);
  out << "$Elements\n" << blocks << ' ' << total << ' ' << (total ? 1 : 0) << ' ' << total << '\n';
  long long tag = 1;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    out << "1 " << c + 1 << " 1 " << curves[c].edges.size() << '\n';
    for (const auto& e : curves[c].edges)
      out << tag++ << ' ' << e[0] + 1 << ' ' << e[1] + 1 << '\n';
  }
  for (std::size_t size : {std::size_t{3}, std::size_t{4}}) {
    const std::size_t count = size == 3 ? ntri : nquad;
    if (!count) continue;
    out << "2 1 " << (size == 3 ? 2 : 3) << ' ' << count << '\n';
    for (const auto& poly : polygons) {
      if (poly.size() != size) continue;
      out << tag++;
      for (int v : poly)
        out << ' ' << v + 1;
      out << '\n';
    }
  }
  out << "$EndElements\n";
  out.flush();
  file.commit();
}

} // namespace

void write_gmsh41(const std::string& path, const std::vector<Vec2>& xy, const std::vector<double>& z,
                  const std::vector<std::vector<int>>& polygons) {
  write_impl(path, xy, z, polygons, {}, {}, false);
}

void write_gmsh41(const std::string& path, const OceanMesh& mesh, const GmshWriteOptions& opt) {
  std::vector<std::vector<int>> polys;
  polys.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    polys.push_back({t[0], t[1], t[2]});
  // A Gmsh group without a name gets the name of its kind, so that read_gmsh recovers it; a group of land and island
  // loops is "land" (islands come back from the loop orientation).
  std::map<int, std::set<BoundaryKind>> tag_kinds;
  for (const auto& s : mesh.segments)
    if (s.source == SegmentSource::PhysicalTag && s.code > 0) tag_kinds[s.code].insert(s.kind);
  std::vector<CurveOut> curves;
  std::map<int, std::string> names;
  for (const auto& s : mesh.segments) {
    CurveOut c;
    if (s.source == SegmentSource::PhysicalTag && s.code > 0) {
      c.physical = s.code;
      if (!s.name.empty()) {
        names.emplace(s.code, s.name);
      } else {
        auto ks = tag_kinds[s.code];
        if (ks.size() > 1) ks.erase(BoundaryKind::Island);
        if (ks.size() == 1) names.emplace(s.code, std::string(to_string(*ks.begin())));
      }
    } else {
      c.physical = 1000 + static_cast<int>(s.kind);
      names.emplace(c.physical, std::string(to_string(s.kind)));
    }
    const std::size_t m = s.nodes.size();
    for (std::size_t i = 0; i + 1 < m; ++i)
      c.edges.push_back({s.nodes[i], s.nodes[i + 1]});
    if (s.closed && m > 2) c.edges.push_back({s.nodes[m - 1], s.nodes[0]});
    if (!c.edges.empty()) curves.push_back(std::move(c));
  }
  write_impl(path, mesh.xy, opt.depth_as_z ? mesh.depth : std::vector<double>{}, polys, curves, names, true);
}

} // namespace bsgen::io
