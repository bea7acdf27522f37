#pragma once
// The Cairo plumbing both picture writers share (draw/picture, draw/timeseries_plot): owning handles, a blank canvas,
// status checks and an atomic PNG write. Internal to the io layer (it exposes cairo.h).

#include <array>
#include <memory>
#include <string>

#include <cairo.h>

namespace bsgen::draw::cairo {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

/// An RGB image surface and its drawing context.
struct Canvas {
  SurfacePtr surface;
  ContextPtr cr;
  int width = 0;
  int height = 0;
};

/// A white width × height image whose context joins and caps lines round. Throws std::runtime_error "path: cannot
/// create image: …" or "path: cannot create drawing context: …" when Cairo fails.
Canvas make_canvas(int width, int height, const std::string& path);

/// Throws std::runtime_error "path: what: <Cairo's message>" unless `status` is success.
void check_status(cairo_status_t status, const std::string& path, const char* what);

/// Encodes `surface` (after checking that `cr` drew without error) as PNG into `path` through an AtomicFile: the
/// file appears whole or not at all. Throws std::runtime_error on drawing, encoding or I/O errors (the AtomicFile's
/// own errors, a cancellation included, are rethrown as they were).
void write_png_atomically(cairo_surface_t* surface, cairo_t* cr, const std::string& path);

/// Source colour from {r, g, b} in [0, 1].
inline void set_rgb(cairo_t* cr, const std::array<double, 3>& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

/// Width of `s` at `size` in DejaVu Sans (bold or not); when `draw`, also drawn with its baseline at y, aligned 0
/// left, 0.5 centre, 1 right of x.
double text(cairo_t* cr, const std::string& s, double x, double y, double size, bool bold, double align,
            bool draw = true);

} // namespace bsgen::draw::cairo
