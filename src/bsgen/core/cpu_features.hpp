#pragma once
// Which vector instruction sets this CPU has, for the kernels that choose a path at run time (DMO, quad smoothing).

namespace bsgen {

/// AVX-512 with the F, VL, BW and DQ subsets (every AVX-512 server CPU since Skylake-SP).
inline bool cpu_has_avx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
}

/// AVX2.
inline bool cpu_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

} // namespace bsgen
