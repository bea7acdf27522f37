// adapt_grid's masking step (adaptation.hpp, step 2): the rules of masking.hpp on the grid after the density pass.
#include "bsgen/adapt/adaptation.hpp"
#include "bsgen/adapt/masking.hpp"

namespace bsgen::adapt_detail {

void Adaptation::mask() {
  res.active.assign(tris.size(), 1);
  if (!options.masks || coast.empty()) return;
  step("mask", [&] {
    res.mask = mask_grid(xy, tris, coast, options.mask, water, progress);
    res.active = res.mask.active;
  });
}

} // namespace bsgen::adapt_detail
