#pragma once
// The netCDF-C library keeps global state and is not thread-safe (Debian builds it without its own locking): two
// datasets used from two threads at once crash it. Every use of it in bsgen (the UGRID writer, the grid.nc reader of
// `bsgen simulate`) holds this lock while a dataset is open, so library calls from several threads (the Python
// module's) stay safe.

#include <mutex>

namespace bsgen::io {

/// The one lock of every netCDF call.
std::mutex& netcdf_mutex();

} // namespace bsgen::io
