#pragma once
// The drawing tests' view of a PNG they wrote: decoded again with Cairo, and kept for a look when asked.

#include <cairo/cairo.h> // the library links Cairo; its include folder is not on the tests' path

#include <cstdint>
#include <cstdlib>
#include <filesystem>

namespace bsgen::test {

/// A PNG file decoded with Cairo: its size and its pixels as 0x00RRGGBB.
class PngImage {
public:
  explicit PngImage(const std::filesystem::path& path) : s_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~PngImage() { cairo_surface_destroy(s_); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
  /// Whether the file was read as a PNG.
  bool ok() const { return cairo_surface_status(s_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s_); }
  int height() const { return cairo_image_surface_get_height(s_); }
  /// Pixel (x, y), 0 ≤ x < width(), 0 ≤ y < height(), as 0x00RRGGBB.
  std::uint32_t rgb(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(s_) + y * cairo_image_surface_get_stride(s_);
    return *reinterpret_cast<const std::uint32_t*>(row + 4 * x) & 0xffffffu; // native-endian 0xAARRGGBB
  }

private:
  cairo_surface_t* s_;
};

/// Copies a picture to $BSGEN_PICTURE_KEEP (a folder) when set, to look at it.
inline void keep_picture(const std::filesystem::path& p) {
  if (const char* dir = std::getenv("BSGEN_PICTURE_KEEP")) {
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(p, std::filesystem::path(dir) / p.filename(),
                               std::filesystem::copy_options::overwrite_existing);
  }
}

} // namespace bsgen::test
