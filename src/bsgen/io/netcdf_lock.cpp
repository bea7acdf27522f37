#include "bsgen/io/netcdf_lock.hpp"

namespace bsgen::io {

std::mutex& netcdf_mutex() {
  static std::mutex m;
  return m;
}

} // namespace bsgen::io
