#pragma once
// One entry point that reads a user's ocean mesh as it is: fort.14 or Gmsh .msh, with the fort.15 (and UTBEST fort.17)
// beside it, lon/lat detection and the projection to metres that every geometric stage works in.

#include <optional>
#include <string>

#include "bsgen/core/error.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/io/gmsh.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen::io {

enum class MeshFormat { Fort14, Gmsh };

struct LoadOptions {
  /// fort.15 to use; empty: the file with the mesh's stem and extension .15 beside it, if present (bahamas.15 next to
  /// bahamas.14; fort.15 next to fort.14).
  std::string forcing;
  /// Look for the .15/.17 beside the mesh when `forcing` is empty.
  bool auto_forcing = true;
  /// Force the coordinate interpretation: true = lon/lat degrees, false = metres. Unset: fort.15 ICS, else the
  /// heuristic of looks_geographic().
  std::optional<bool> geographic;
  /// Options for .msh input (boundary kinds per physical tag, default depth).
  GmshReadOptions gmsh;
};

/// A mesh as read plus everything that came with it.
struct LoadedMesh {
  std::string path;
  MeshFormat format = MeshFormat::Fort14;
  OceanMesh input;  ///< as in the file (file coordinates), crs.kind Geographic when lon/lat was detected
  OceanMesh metric; ///< the same mesh in metres (CPP-projected when geographic, else identical to `input`)
  std::optional<Fort15> fort15;
  std::string fort15_path;
  std::optional<Fort17> fort17;
  std::string fort17_path;
  bool depth_from_file = true; ///< false for .msh files without depth (default_depth used)
  GmshFileInfo gmsh;           ///< for .msh input: version, physical groups and the kind each was given
  SourceLines lines;           ///< the file line of every node, element and segment node of `input`
};

/// Reads the mesh at `path`. The format comes from the extension (.14, .grd → fort.14; .msh → Gmsh), else from the
/// first line ($MeshFormat → Gmsh). A fort.17 beside a fort.14 overrides the boundary kinds of the edges it lists
/// (land, radiation, river, sea) when its edge count matches the mesh; otherwise it is ignored with a warning.
/// Lon/lat input (fort.15 ICS, the option, else looks_geographic) is projected with project_to_metres: a domain across
/// the 180° meridian or in 0…360 is projected continuously; one round the globe or with a node at a pole is refused.
/// Throws InputError for malformed files (file:line: problem) and OptionError for contradictory options
/// (`--open-boundary` for a fort.14; --cartesian for coordinates that cross the 180° meridian as longitudes).
LoadedMesh load_mesh(const std::string& path, const LoadOptions& options, Diagnostics& diag);

/// A mesh built in memory (the Python module's Mesh.from_arrays), checked and repaired as read_fort14 checks a file's
/// (tidy_boundary_lists, validate_mesh, orient_boundary_lists; messages name `name`, with entity numbers for lines),
/// then treated as load_mesh treats one read: the fort.15 of options.forcing (nothing is looked for beside it), lon/lat
/// detection and the projection to metres. `name` is also LoadedMesh::path (report.json's input file; its stem names
/// the ExaStencils files). Throws InputError and OptionError as load_mesh does.
LoadedMesh load_mesh_arrays(OceanMesh mesh, const std::string& name, const LoadOptions& options, Diagnostics& diag);

} // namespace bsgen::io
