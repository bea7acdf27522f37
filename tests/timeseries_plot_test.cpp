// Tests of the station time-series figure (draw/timeseries_plot): a valid PNG of the requested width, not blank (many
// colours, both series' colours present), panel grid and omitted panels, dense series, determinism, argument checks.

#include "bsgen/draw/timeseries_plot.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "png_image.hpp"
#include "test_support.hpp"

using namespace bsgen;
using bsgen::test::TempDir;

namespace {

/// The decoded image: distinct colours, and how many pixels lie near a colour.
class Decoded : public test::PngImage {
public:
  using PngImage::PngImage;
  std::size_t distinct_colours() const {
    std::set<std::uint32_t> c;
    for (int y = 0; y < height(); ++y)
      for (int x = 0; x < width(); ++x)
        c.insert(rgb(x, y));
    return c.size();
  }
  std::size_t near(int r, int g, int b, int tol = 12) const {
    std::size_t n = 0;
    for (int y = 0; y < height(); ++y)
      for (int x = 0; x < width(); ++x) {
        const std::uint32_t p = rgb(x, y);
        if (std::abs(int(p >> 16 & 255) - r) <= tol && std::abs(int(p >> 8 & 255) - g) <= tol &&
            std::abs(int(p & 255) - b) <= tol)
          ++n;
      }
    return n;
  }
};

bool has_png_magic(const std::filesystem::path& p) {
  const std::string b = bsgen::test::read_text_file(p);
  return b.size() > 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

/// Storage for `stations` panels of two tidal series over `days` days at `dt` seconds.
struct Data {
  std::vector<double> t;
  std::vector<std::vector<double>> a, b;
  Data(int stations, double days, double dt) {
    for (double x = 0.0; x <= days * 86400.0 + 1e-9; x += dt)
      t.push_back(x);
    const double w = 2.0 * M_PI / 44712.0;
    for (int s = 0; s < stations; ++s) {
      std::vector<double> va, vb;
      for (double x : t) {
        const double ramp = std::min(1.0, x / 43200.0);
        va.push_back(ramp * (0.3 + 0.05 * s) * std::sin(w * x + 0.3 * s));
        vb.push_back(ramp * (0.3 + 0.05 * s) * 1.05 * std::sin(w * x + 0.3 * s + 0.08));
      }
      a.push_back(std::move(va));
      b.push_back(std::move(vb));
    }
  }
  draw::TimeSeriesFigure figure() const {
    draw::TimeSeriesFigure f;
    f.title = "Station elevation";
    f.subtitle = "test";
    f.series_labels = {"mesh/stations.csv", "grid/stations.csv"};
    f.window_s = std::make_pair(6.0 * 3600.0, t.back());
    for (std::size_t s = 0; s < a.size(); ++s)
      f.panels.push_back({"station " + std::to_string(s), {{t, a[s]}, {t, b[s]}}, "RMS 0.01 m (1.0 %)"});
    return f;
  }
};

constexpr int kBlue[3] = {0, 89, 178};    // series 0: (0.00, 0.35, 0.70)
constexpr int kOrange[3] = {230, 84, 13}; // series 1: (0.90, 0.33, 0.05)

} // namespace

TEST(TimeseriesPlot, ValidNonBlankPngWithBothSeries) {
  TempDir dir;
  const Data d(4, 3.0, 600.0);
  draw::TimeSeriesFigure f = d.figure();
  f.width = 1200;
  const auto path = dir / "fig.png";
  EXPECT_EQ(draw::render_timeseries_png(path.string(), f), 4u);
  test::keep_picture(path);
  ASSERT_TRUE(has_png_magic(path));
  EXPECT_GT(std::filesystem::file_size(path), 20000u);
  const Decoded img(path);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 1200);
  EXPECT_GT(img.height(), 500);
  EXPECT_LT(img.height(), 1200);
  EXPECT_GT(img.distinct_colours(), 50u); // anti-aliased curves, text, shading: far from a blank image
  EXPECT_GT(img.near(kBlue[0], kBlue[1], kBlue[2]), 1000u);
  EXPECT_GT(img.near(kOrange[0], kOrange[1], kOrange[2]), 1000u);
  EXPECT_GT(img.near(237, 237, 237, 1), 5000u); // the shaded spin-up
  // Nothing but the PNG is left in the folder (atomic write).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1);
}

TEST(TimeseriesPlot, PanelGridAndOmittedPanels) {
  TempDir dir;
  const Data d(15, 1.0, 900.0);
  draw::TimeSeriesFigure f = d.figure();
  f.width = 1000;
  const auto many = dir / "many.png";
  EXPECT_EQ(draw::render_timeseries_png(many.string(), f), 12u); // default max_panels: 12 of 15
  test::keep_picture(many);
  f.panels.resize(12); // the same 12 panels, none omitted: no footnote line
  const auto twelve = dir / "twelve.png";
  EXPECT_EQ(draw::render_timeseries_png(twelve.string(), f), 12u);
  f.panels.resize(1);
  const auto one = dir / "one.png";
  EXPECT_EQ(draw::render_timeseries_png(one.string(), f), 1u);
  test::keep_picture(one);
  const Decoded m(many), tw(twelve), on(one);
  ASSERT_TRUE(m.ok() && tw.ok() && on.ok());
  EXPECT_EQ(m.width(), 1000);
  EXPECT_GT(m.height(), tw.height()); // the line naming the omitted stations
  EXPECT_LT(m.height(), tw.height() + 30);
  // The omitted panels' series are not drawn: 12 of 15 panels, so the 12-panel figures hold the same curve pixels.
  EXPECT_NEAR(double(m.near(kBlue[0], kBlue[1], kBlue[2])), double(tw.near(kBlue[0], kBlue[1], kBlue[2])), 50.0);
  EXPECT_GT(on.near(kBlue[0], kBlue[1], kBlue[2]), 500u);
  f.max_panels = 2;
  f.panels = d.figure().panels;
  EXPECT_EQ(draw::render_timeseries_png((dir / "two.png").string(), f), 2u);
}

TEST(TimeseriesPlot, DenseSeriesAndGapsAndDeterminism) {
  TempDir dir;
  Data d(2, 2.0, 1.0); // 172 801 samples per curve: drawn as a per-column envelope
  d.a[0][5000] = NAN;  // a gap, not a failure
  draw::TimeSeriesFigure f = d.figure();
  f.width = 800;
  const auto p1 = dir / "dense1.png", p2 = dir / "dense2.png";
  draw::render_timeseries_png(p1.string(), f);
  draw::render_timeseries_png(p2.string(), f);
  test::keep_picture(p1);
  EXPECT_EQ(bsgen::test::read_text_file(p1), bsgen::test::read_text_file(p2));
  const Decoded img(p1);
  ASSERT_TRUE(img.ok());
  EXPECT_GT(img.near(kBlue[0], kBlue[1], kBlue[2]), 300u);
  EXPECT_GT(img.near(kOrange[0], kOrange[1], kOrange[2]), 300u);
}

TEST(TimeseriesPlot, RejectsInvalidFigures) {
  TempDir dir;
  const std::string path = (dir / "x.png").string();
  const Data d(1, 1.0, 3600.0);
  draw::TimeSeriesFigure f = d.figure();
  draw::TimeSeriesFigure g = f;
  g.panels.clear();
  EXPECT_THROW(draw::render_timeseries_png(path, g), std::invalid_argument);
  g = f;
  g.width = 100;
  EXPECT_THROW(draw::render_timeseries_png(path, g), std::invalid_argument);
  g = f;
  g.max_panels = 0;
  EXPECT_THROW(draw::render_timeseries_png(path, g), std::invalid_argument);
  g = f;
  g.panels[0].curves[1].value = std::span<const double>(d.b[0]).first(2);
  EXPECT_THROW(draw::render_timeseries_png(path, g), std::invalid_argument);
  g = f;
  g.series_labels.assign(7, "x");
  EXPECT_THROW(draw::render_timeseries_png(path, g), std::invalid_argument);
  const std::vector<double> nan(d.t.size(), NAN);
  g = f;
  g.panels[0].curves = {{d.t, nan}};
  EXPECT_THROW(draw::render_timeseries_png(path, g), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
  // An unwritable path is a runtime_error, and nothing is left behind.
  EXPECT_THROW(draw::render_timeseries_png((dir / "no" / "such" / "x.png").string(), f), std::runtime_error);
}
