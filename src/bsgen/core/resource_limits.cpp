#include "bsgen/core/resource_limits.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

#include "bsgen/core/error.hpp"

namespace bsgen {

namespace {

constexpr std::uint64_t max_index = std::numeric_limits<std::int32_t>::max();

/// "12.3 GB" (decimal units, as `free -h` users read them closely enough).
std::string gigabytes(std::uint64_t bytes) { return fmt::format("{:.1f} GB", static_cast<double>(bytes) / 1e9); }

/// The first number of a one-line file ("max" or unreadable: 0).
std::uint64_t read_number(const char* path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word.empty() || word.find_first_not_of("0123456789") != std::string::npos) return 0;
  try {
    return std::stoull(word);
  } catch (...) {
    return 0;
  }
}

std::uint64_t estimate_bytes(std::uint64_t triangles, std::uint64_t input_file_bytes) {
  return generate_base_bytes + triangles * generate_bytes_per_triangle +
         input_file_bytes * generate_bytes_per_input_byte;
}

} // namespace

std::uint64_t available_memory_bytes() noexcept {
  std::uint64_t avail = 0;
  try {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kb = 0;
    std::string unit;
    while (in >> key >> kb) {
      std::getline(in, unit);
      if (key == "MemAvailable:") {
        avail = kb * 1024;
        break;
      }
    }
    if (avail == 0) {
      const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
      if (pages > 0 && page > 0) avail = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
    }
    // A container's memory limit binds before the host's free memory.
    const std::uint64_t limit = read_number("/sys/fs/cgroup/memory.max");
    if (limit > 0) {
      const std::uint64_t used = read_number("/sys/fs/cgroup/memory.current");
      const std::uint64_t left = limit > used ? limit - used : 0;
      avail = avail == 0 ? left : std::min(avail, left);
    }
  } catch (...) {
    return avail;
  }
  return avail;
}

ResourceEstimate check_generate_resources(long long blocks, long long block_elements, std::uint64_t input_file_bytes,
                                          std::uint64_t available_bytes) {
  if (blocks < 1) throw OptionError(fmt::format("--blocks must be at least 1 (got {})", blocks));
  if (block_elements < 1)
    throw OptionError(fmt::format("--block-elements must be at least 1 (got {})", block_elements));
  if (block_elements > max_block_elements)
    throw OptionError(fmt::format("--block-elements {} is too large: at most {} triangles per block (n = {} nodes per "
                                  "block edge) are supported",
                                  block_elements, max_block_elements, 4097));
  ResourceEstimate e;
  const auto nb = static_cast<std::uint64_t>(blocks), u = static_cast<std::uint64_t>(block_elements);
  // Both factors are below 2^31 and 2^25 here, so the products cannot overflow 64 bits.
  e.triangles = nb * u;
  const auto side = static_cast<std::uint64_t>(std::llround(std::sqrt(static_cast<double>(u) / 2.0))) + 1;
  e.nodes = nb * side * side;
  const std::uint64_t max_blocks_at_u = std::max<std::uint64_t>(1, max_index / std::max(u, side * side));
  if (e.triangles > max_index || e.nodes > max_index)
    throw OptionError(fmt::format("--blocks {} x --block-elements {} = {} triangles ({} nodes) exceeds the 32-bit "
                                  "indices of the grid (at most {}); use at most --blocks {} at this --block-elements",
                                  blocks, block_elements, e.triangles, e.nodes, max_index, max_blocks_at_u));
  e.bytes = estimate_bytes(e.triangles, input_file_bytes);
  e.available_bytes = available_bytes;
  if (available_bytes > 0 && e.bytes > available_bytes) {
    const std::uint64_t fixed = estimate_bytes(0, input_file_bytes);
    const std::uint64_t fit =
        available_bytes > fixed ? (available_bytes - fixed) / (u * generate_bytes_per_triangle) : 0;
    throw OptionError(fmt::format(
        "--blocks {} x --block-elements {} = {} triangles would need about {} of memory (about {} bytes per "
        "triangle), but only {} are available; {}",
        blocks, block_elements, e.triangles, gigabytes(e.bytes), generate_bytes_per_triangle,
        gigabytes(available_bytes),
        fit > 0 ? fmt::format("at this --block-elements at most about --blocks {} fits", fit)
                : std::string("not even one block of this size fits; use a smaller --block-elements")));
  }
  return e;
}

ResourceEstimate check_generate_resources(long long blocks, long long block_elements,
                                          const std::filesystem::path& input) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(input, ec);
  return check_generate_resources(blocks, block_elements, ec ? 0 : static_cast<std::uint64_t>(size),
                                  available_memory_bytes());
}

} // namespace bsgen
