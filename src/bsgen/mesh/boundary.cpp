#include "bsgen/mesh/boundary.hpp"

namespace bsgen {

std::string_view to_string(BoundaryKind kind) {
  switch (kind) {
  case BoundaryKind::Interior: return "interior";
  case BoundaryKind::OpenSea: return "open_sea";
  case BoundaryKind::Land: return "land";
  case BoundaryKind::Island: return "island";
  case BoundaryKind::River: return "river";
  case BoundaryKind::Radiation: return "radiation";
  case BoundaryKind::Barrier: return "barrier";
  case BoundaryKind::Other: return "other";
  }
  return "other";
}

BoundaryKind kind_from_ibtype(int ibtype) {
  switch (ibtype) {
  case 0:
  case 10:
  case 20:
  case 40:
  case 41: return BoundaryKind::Land;
  case 1:
  case 11:
  case 21: return BoundaryKind::Island;
  case 2:
  case 12:
  case 22:
  case 52: return BoundaryKind::River;
  case 30:
  case 32: return BoundaryKind::Radiation;
  case 3:
  case 13:
  case 23:
  case 4:
  case 24:
  case 5:
  case 25:
  case 64: return BoundaryKind::Barrier;
  default: return BoundaryKind::Other;
  }
}

int ibtype_extra_columns(int ibtype) {
  switch (ibtype) {
  case 3:
  case 13:
  case 23: return 2;
  case 4:
  case 24:
  case 64: return 4;
  case 5:
  case 25: return 7;
  default: return 0;
  }
}

bool ibtype_has_paired_node(int ibtype) {
  switch (ibtype) {
  case 4:
  case 24:
  case 5:
  case 25:
  case 64: return true;
  default: return false;
  }
}

int exastencils_code(BoundaryKind kind) {
  switch (kind) {
  case BoundaryKind::Interior: return 0;
  case BoundaryKind::OpenSea: return -1100;
  case BoundaryKind::River: return -1101;
  case BoundaryKind::Radiation: return -1102;
  case BoundaryKind::Island: return -101;
  case BoundaryKind::Land:
  case BoundaryKind::Barrier:
  case BoundaryKind::Other: return -100;
  }
  return -100;
}

} // namespace bsgen
