#pragma once
// Repairs of boundary lists as real fort.14 files write them (OceanMesh2D, SMS, hand edits), where ADCIRC reads them
// without complaint: repeated nodes, loops closed by repeating their first node, lists written against the boundary's
// orientation, and the back faces of internal barriers.

#include <string>

#include "bsgen/core/error.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/validate.hpp"

namespace bsgen {

/// Before validation (node indices in range, nothing else assumed):
///  - a node repeated consecutively in any list is kept once (warning "boundary.duplicate_node"); the repetition's
///    paired node and barrier values go with it;
///  - a land list (SegmentSource::LandList) of at least three nodes whose last node repeats its first is a closed loop:
///    the repetition is dropped and the segment marked `closed` (note "boundary.closed_by_repeat": ADCIRC's manual
///    asks for this form, so it is no quirk).
/// `lines.segment` follows every change.
void tidy_boundary_lists(OceanMesh& mesh, const std::string& file, SourceLines& lines, Diagnostics& diag);

/// After validate_mesh (the OceanMesh invariants hold): a land list (SegmentSource::LandList) of at least three nodes
/// whose closing edge last → first is a boundary edge that no segment names, used by one triangle, is a loop and
/// marked `closed` (islands are usually listed without repeating their first node). Before orient_boundary_lists: a
/// reversed loop keeps its first node.
void close_loops_by_geometry(OceanMesh& mesh);

/// After validate_mesh (the OceanMesh invariants hold):
///  - a land list whose every edge runs with the domain on its right is reversed, with its paired nodes, barrier
///    values and lines (warning "boundary.reversed_list"; ADCIRC's NBVV keeps land on the right, i.e. the domain on
///    the left); a closed list keeps its first node. Open lists (NBDV) keep their order: ADCIRC does not prescribe
///    their direction and the fort.15 tables follow it;
///  - internal barriers (IBTYPE 4/24/5/25/64) whose paired nodes (the back face) are the front node itself or do not
///    span boundary edges one after the other are reported (warning "boundary.barrier_back_face"): the back face then
///    keeps the default wall kind.
/// Throws InputError naming the line for a land list that runs with the domain on its left for part of its length and
/// on its right for the rest: it walks back along the boundary over edges it has just named, which no solver can
/// give one normal direction.
void orient_boundary_lists(OceanMesh& mesh, const std::string& file, SourceLines& lines, Diagnostics& diag);

} // namespace bsgen
