#pragma once
// Internal to report/: JSON values that several of its reports write the same way.

#include <cmath>

#include <nlohmann/json.hpp>

#include "bsgen/metrics/quality.hpp"

namespace bsgen::detail {

/// `x` as a JSON number, or null where it is not finite (JSON has no NaN or infinity).
inline nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// The object {"min", "mean", "histogram"} of a quality summary (min and mean through finite_or_null); each report
/// adds its own keys to it.
inline nlohmann::json quality_summary_json(const QualityStats& q) {
  return {{"min", finite_or_null(q.min)}, {"mean", finite_or_null(q.mean)}, {"histogram", q.histogram}};
}

} // namespace bsgen::detail
