#pragma once
// Up-front refusal of requests the machine cannot hold: `bsgen generate` estimates its peak memory from N_B, U and
// the input file's size before any work, so that a huge request fails in a millisecond with the estimate instead of
// after minutes (or by the kernel's OOM killer).

#include <cstdint>
#include <filesystem>

namespace bsgen {

/// What a generate request needs and what the machine has.
struct ResourceEstimate {
  std::uint64_t triangles = 0;       ///< N_B·U
  std::uint64_t nodes = 0;           ///< upper bound N_B·n² (shared block sides counted twice)
  std::uint64_t bytes = 0;           ///< estimated peak resident memory
  std::uint64_t available_bytes = 0; ///< memory the run may use (0: unknown, not checked)
};

/// Peak memory of `bsgen generate` per grid triangle (the block grid, its one-rings and fan tables, DMO buffers,
/// attributes, the VTU/NetCDF/picture buffers): the slope of peak RSS over grid size on real runs, rounded up
/// (docs/results.md, "Figures behind constants and comments").
inline constexpr std::uint64_t generate_bytes_per_triangle = 1000;
/// Peak memory per byte of input file (parsed mesh, size/depth fields, half-edge copies, locators): about three times
/// what `bsgen info` holds for a parsed mesh (45 MB for the 7 MB mediterranean.14); an estimate, not a measurement.
inline constexpr std::uint64_t generate_bytes_per_input_byte = 20;
/// Fixed part (libraries, Cairo/NetCDF state).
inline constexpr std::uint64_t generate_base_bytes = 64ull << 20;
/// Largest U accepted (n = 4097 nodes per block edge): far beyond any solver's block, well inside int indices.
inline constexpr long long max_block_elements = 2ll * 4096 * 4096;

/// Memory this process may still use: the smaller of MemAvailable (/proc/meminfo; sysconf(_SC_AVPHYS_PAGES) where
/// that file is missing) and the cgroup v2 limit minus current usage (/sys/fs/cgroup/memory.max, memory.current)
/// when one is set. 0 when nothing can be read. Never throws.
std::uint64_t available_memory_bytes() noexcept;

/// Estimates a generate request of `blocks` N_B blocks of `block_elements` U triangles each, from an input file of
/// `input_file_bytes`, and refuses it when it cannot run.
/// Preconditions: none (any values are checked).
/// Returns the estimate when the request fits (available_bytes = 0 skips the memory comparison).
/// Throws OptionError when blocks < 1 or block_elements < 1, block_elements > max_block_elements, N_B·U or the node
/// count exceeds 32-bit indices (2^31 − 1), or bytes > available_bytes; the message states the estimate, the memory
/// available and the largest N_B that fits at this U.
ResourceEstimate check_generate_resources(long long blocks, long long block_elements, std::uint64_t input_file_bytes,
                                          std::uint64_t available_bytes);

/// The same for the input file `input` (its size; 0 when it cannot be read, the loader reports that later) and
/// available_memory_bytes(). What `bsgen generate` calls before any work.
ResourceEstimate check_generate_resources(long long blocks, long long block_elements,
                                          const std::filesystem::path& input);

} // namespace bsgen
