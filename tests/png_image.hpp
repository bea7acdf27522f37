#pragma once
// The drawing tests' view of a PNG they wrote: its header, decoded again with Cairo, and kept for a look when asked.

#include <cairo/cairo.h> // the library links Cairo; its include folder is not on the tests' path

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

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

/// What read_header finds of a PNG file.
struct PngHeader {
  bool signature = false;
  std::uint32_t width = 0, height = 0;
  std::uintmax_t bytes = 0;
};

/// The PNG signature and the IHDR chunk (always first: bytes 8–15 length and "IHDR", 16–23 width and height).
inline PngHeader read_header(const std::filesystem::path& path) {
  PngHeader h;
  std::ifstream in(path, std::ios::binary);
  unsigned char b[24] = {};
  if (!in.read(reinterpret_cast<char*>(b), 24)) return h;
  static constexpr unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  h.signature = std::equal(sig, sig + 8, b) && std::string(reinterpret_cast<char*>(b + 12), 4) == "IHDR";
  auto be32 = [&](int o) {
    return std::uint32_t(b[o]) << 24 | std::uint32_t(b[o + 1]) << 16 | std::uint32_t(b[o + 2]) << 8 | b[o + 3];
  };
  h.width = be32(16);
  h.height = be32(20);
  h.bytes = std::filesystem::file_size(path);
  return h;
}

/// The decoded image: pixel (x, y) as 0–255 RGB, and where it is red.
class Image : public test::PngImage {
public:
  using PngImage::PngImage;
  std::array<int, 3> at(int x, int y) const {
    const auto px = rgb(x, y);
    return {int(px >> 16 & 255), int(px >> 8 & 255), int(px & 255)};
  }
  bool red(int x, int y) const {
    const auto c = at(x, y);
    return c[0] > 200 && c[1] < 70 && c[2] < 70;
  }
  /// Fraction of red pixels and their centroid.
  double red_fraction(double* cx = nullptr, double* cy = nullptr) const {
    double n = 0, sx = 0, sy = 0;
    for (int y = 0; y < height(); ++y)
      for (int x = 0; x < width(); ++x)
        if (red(x, y)) ++n, sx += x, sy += y;
    if (cx) *cx = n > 0 ? sx / n : -1;
    if (cy) *cy = n > 0 ? sy / n : -1;
    return n / (double(width()) * height());
  }
};

} // namespace bsgen::test
