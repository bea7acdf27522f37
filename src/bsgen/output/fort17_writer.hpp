#pragma once
// Writer of the UTBEST / DG-ADCIRC edge file fort.17 in the layout io/fort17.hpp reads (and the shared bahamas.17
// has): the edge list, the element → edge table, the five edge sections, then the forcing groups.

#include <string>
#include <vector>

#include "bsgen/io/fort17.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen::output {

/// The fort.17 of `mesh`, as read_fort17 would return it:
///  - edges numbered by a walk over the triangles in order, each triangle's edge opposite its j-th vertex for
///    j = 0, 1, 2 (edge j of triangle t is (t[j+1], t[j+2]), the order of bahamas.17); an edge gets its number where
///    first met, with its nodes in that triangle's (counter-clockwise) order, elements[0] that triangle and
///    elements[1] the other one (−1 on the boundary);
///  - element_edges: per triangle its three edge numbers in that order;
///  - sections from boundary_edges(mesh): interior edges, then land (Land, Island, Barrier, Other: fort.17 has no
///    island or barrier section), radiation, river and open-sea edges, each in edge-number order;
///  - no constituents (fill them in before write_fort17).
io::Fort17 fort17_of(const OceanMesh& mesh);

/// Writes `f` as a fort.17 text file (1-based ids, section counts commented like bahamas.17, one "emo efa" line per
/// open-sea edge and constituent, shortest round-trip numbers), atomically. Throws std::invalid_argument when a
/// constituent's emo or efa size differs from f.sea.size(); std::runtime_error on I/O failure.
void write_fort17(const std::string& path, const io::Fort17& f);

} // namespace bsgen::output
