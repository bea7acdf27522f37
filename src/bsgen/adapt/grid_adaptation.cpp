#include "bsgen/adapt/grid_adaptation.hpp"

#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include "bsgen/adapt/adaptation.hpp"
#include "bsgen/core/error.hpp"

namespace bsgen {

namespace {

void check_dmo(std::initializer_list<const DmoParams*> params) {
  for (const DmoParams* p : params)
    dmo::detail::check_params(*p);
}

} // namespace

void AdaptDensityOptions::validate() const {
  if (!(outside_size_factor >= 1.0 && outside_size_factor <= 100.0))
    throw OptionError("adapt: density.outside_size_factor must be in [1, 100]");
  if (!(spared_island_area >= 0.0) || !std::isfinite(spared_island_area))
    throw OptionError("adapt: density.spared_island_area must be ≥ 0");
  if (!(q_hat >= 0.0 && q_hat < 1.0)) throw OptionError("adapt: density.q_hat must be in [0, 1)");
  if (coarse_levels < 0) throw OptionError("adapt: density.coarse_levels must be ≥ 0");
  check_dmo({&first, &coarse, &final_pass, &wiggle, &masked});
}

void AdaptPullOptions::validate() const {
  if (rounds < 0) throw OptionError("adapt: pull.rounds must be ≥ 0");
  if (relax_rings < -1) throw OptionError("adapt: pull.relax_rings must be ≥ −1");
  if (!(pull.min_quality >= 0.0 && pull.min_quality < 1.0))
    throw OptionError("adapt: pull.pull.min_quality must be in [0, 1)");
  check_dmo({&relax, &boundary});
}

void AdaptFitOptions::validate() const {
  if (rounds < 0) throw OptionError("adapt: fit.rounds must be ≥ 0");
  if (!(reach > 0.0) || !std::isfinite(reach)) throw OptionError("adapt: fit.reach must be > 0");
  if (max_rounds < rounds) throw OptionError("adapt: fit.max_rounds must be ≥ fit.rounds");
  if (!(unmasked_min_quality >= 0.0 && unmasked_min_quality < 1.0))
    throw OptionError("adapt: fit.unmasked_min_quality must be in [0, 1)");
  if (relax_iterations < 0) throw OptionError("adapt: fit.relax_iterations must be ≥ 0");
  if (relax_rings < -1) throw OptionError("adapt: fit.relax_rings must be ≥ −1");
  if (!(mapping.min_quality >= 0.0 && mapping.min_quality < 1.0))
    throw OptionError("adapt: fit.mapping.min_quality must be in [0, 1)");
  if (!(mapping.max_path_ratio >= 1.0)) throw OptionError("adapt: fit.mapping.max_path_ratio must be ≥ 1");
  if (!(mapping.on_contour_tolerance >= 0.0)) throw OptionError("adapt: fit.mapping.on_contour_tolerance must be ≥ 0");
}

void AdaptSlideOptions::validate() const {
  if (!(q_hat >= 0.0 && q_hat < 1.0)) throw OptionError("adapt: slide.q_hat must be in [0, 1)");
  check_dmo({&dmo});
}

void AdaptPolishOptions::validate() const {
  if (!(quality >= 0.0 && quality < 1.0)) throw OptionError("adapt: polish.quality must be in [0, 1)");
  if (rounds < 0) throw OptionError("adapt: polish.rounds must be ≥ 0");
  check_dmo({&dmo});
}

void AdaptClipOptions::validate() const {
  if (!(quality >= 0.0 && quality < 1.0)) throw OptionError("adapt: clip.quality must be in [0, 1)");
}

void AdaptReleaseOptions::validate() const {
  if (!(quality >= 0.0 && quality < 1.0)) throw OptionError("adapt: release.quality must be in [0, 1)");
  if (!(reach >= 0.0) || !std::isfinite(reach)) throw OptionError("adapt: release.reach must be ≥ 0");
  check_dmo({&dmo});
}

void AdaptClosureOptions::validate() const {
  if (rounds < 0) throw OptionError("adapt: closure.rounds must be ≥ 0");
  if (!(land_fraction >= 0.0 && land_fraction < 1.0))
    throw OptionError("adapt: closure.land_fraction must be in [0, 1)");
}

void AdaptOptions::validate() const {
  density.validate();
  pull.validate();
  mask.validate();
  fit.validate();
  slide.validate();
  polish.validate();
  clip.validate();
  release.validate();
  closure.validate();
}

AdaptResult adapt_grid(BlockGrid& grid, const Coastline& coast, const ScalarGrid& size, const AdaptOptions& options,
                       Progress* progress, const InputWater* water) {
  options.validate();
  if (size.empty()) throw std::invalid_argument("adapt_grid: empty size field");
  // The steps of grid_adaptation.hpp in their order (adaptation.hpp states what each guarantees).
  adapt_detail::Adaptation a(grid, coast, size, options, progress, water);
  a.density_pass();
  a.pull_to_coast();
  a.mask();
  a.prepare_fitting();
  a.fit();
  a.slide();
  a.density_final();
  a.masked_part();
  a.polish();
  a.clip();
  a.release();
  a.closure();
  return a.finish();
}

} // namespace bsgen
