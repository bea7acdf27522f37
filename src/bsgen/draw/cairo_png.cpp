#include "bsgen/draw/cairo_png.hpp"

#include <exception>
#include <stdexcept>
#include <string_view>

#include "bsgen/io/atomic_file.hpp"

namespace bsgen::draw::cairo {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;

namespace {

struct PngSink {
  AtomicFile* file = nullptr;
  std::exception_ptr error;
};

cairo_status_t png_write(void* closure, const unsigned char* data, unsigned int length) {
  auto* sink = static_cast<PngSink*>(closure);
  try { // exceptions must not cross Cairo's C frames
    sink->file->write({reinterpret_cast<const char*>(data), length});
    return CAIRO_STATUS_SUCCESS;
  } catch (...) {
    sink->error = std::current_exception();
    return CAIRO_STATUS_WRITE_ERROR;
  }
}

} // namespace

void check_status(cairo_status_t status, const std::string& path, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(path + ": " + what + ": " + cairo_status_to_string(status));
}

Canvas make_canvas(int width, int height, const std::string& path) {
  Canvas c;
  c.width = width;
  c.height = height;
  c.surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  check_status(cairo_surface_status(c.surface.get()), path, "cannot create image");
  c.cr.reset(cairo_create(c.surface.get()));
  check_status(cairo_status(c.cr.get()), path, "cannot create drawing context");
  cairo_set_source_rgb(c.cr.get(), 1.0, 1.0, 1.0);
  cairo_paint(c.cr.get());
  cairo_set_line_join(c.cr.get(), CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(c.cr.get(), CAIRO_LINE_CAP_ROUND);
  return c;
}

void write_png_atomically(cairo_surface_t* surface, cairo_t* cr, const std::string& path) {
  check_status(cairo_status(cr), path, "drawing failed");
  cairo_surface_flush(surface);
  AtomicFile file(path);
  PngSink sink{&file, nullptr};
  const cairo_status_t st = cairo_surface_write_to_png_stream(surface, png_write, &sink);
  if (sink.error) std::rethrow_exception(sink.error);
  check_status(st, path, "cannot encode PNG");
  file.commit();
}

double text(cairo_t* cr, const std::string& s, double x, double y, double size, bool bold, double align, bool draw) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  if (draw) {
    cairo_move_to(cr, x - align * ext.x_advance, y);
    cairo_show_text(cr, s.c_str());
  }
  return ext.x_advance;
}

} // namespace bsgen::draw::cairo
