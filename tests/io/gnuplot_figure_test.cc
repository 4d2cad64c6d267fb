#include "lookahead/io/gnuplot_figure.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "io/test_directory.h"
#include "test_utilities/file_contents.h"

namespace lookahead {
namespace {

using ::lookahead::testing::ScratchDirectory;
using test::ReadFile;

void ExpectPng(const std::filesystem::path& path) {
  const std::string content = ReadFile(path);
  ASSERT_GT(content.size(), 1000u) << path;
  // The 8-byte PNG signature.
  EXPECT_EQ(content.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
}

void ExpectSvg(const std::filesystem::path& path) {
  const std::string content = ReadFile(path);
  EXPECT_NE(content.find("<svg"), std::string::npos) << path;
  EXPECT_NE(content.find("</svg>"), std::string::npos) << path;
}

Series Line(std::string label, double slope, double offset, int points = 50) {
  Series series;
  series.label = std::move(label);
  for (int i = 0; i < points; ++i) {
    const double x = static_cast<double>(i) / (points - 1);
    series.x.push_back(x);
    series.y.push_back(offset + slope * x);
  }
  return series;
}

class GnuplotFigureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not installed";
  }
  ScratchDirectory dir_;
};

TEST_F(GnuplotFigureTest, LineChartRendersPngAndSvgWithoutLeftovers) {
  Figure figure;
  figure.title = "Tracking: y(t) and r(t)";
  figure.x_label = "t [s]";
  figure.y_label = "y";
  figure.series.push_back(Line("reference r(t)", 1.0, 0.0));
  figure.series.push_back(Line("output y(t), \"quoted\" and back\\slash", 0.9, 0.05));
  figure.series.back().style = "dashed";
  Series points = Line("samples", 0.5, 0.2, 8);
  points.style = "points";
  figure.series.push_back(points);
  RenderFigure(figure, dir_.path() / "tracking");
  ExpectPng(dir_.path() / "tracking.png");
  ExpectSvg(dir_.path() / "tracking.svg");
  EXPECT_NE(ReadFile(dir_.path() / "tracking.svg").find("back\\slash"), std::string::npos)
      << "label must be rendered literally";
  EXPECT_EQ(dir_.Entries(), (std::vector<std::string>{"tracking.png", "tracking.svg"}));
}

TEST_F(GnuplotFigureTest, LogAxesNonFiniteValuesAndPngOnly) {
  Figure figure;
  figure.log_x = true;
  figure.log_y = true;
  figure.y_range = AxisRange{1e-12, 1.0};
  Series series;
  series.label = "error";
  for (int i = 1; i <= 20; ++i) {
    series.x.push_back(std::pow(2.0, i));
    series.y.push_back(i == 10 ? std::numeric_limits<double>::quiet_NaN() : std::pow(2.0, -i));
  }
  figure.series.push_back(series);
  RenderOptions options;
  options.write_svg = false;
  options.keep_script = true;
  RenderFigure(figure, dir_.path() / "convergence", options);
  ExpectPng(dir_.path() / "convergence.png");
  EXPECT_EQ(dir_.Entries(), (std::vector<std::string>{"convergence.gp", "convergence.png"}));
  const std::string script = ReadFile(dir_.path() / "convergence.gp");
  EXPECT_NE(script.find("set logscale x 10"), std::string::npos);
  EXPECT_NE(script.find("NaN"), std::string::npos);
  EXPECT_EQ(script.find(".tmp."), std::string::npos) << "kept script names the final files";
}

TEST_F(GnuplotFigureTest, UniformAndNonUniformHeatMapsRender) {
  HeatMap map;
  map.title = "stability";
  map.x_label = "T";
  map.y_label = "alpha";
  map.colorbar_label = "spectral radius";
  for (int i = 0; i < 30; ++i) map.x.push_back(0.05 * (i + 1));
  for (int j = 0; j < 20; ++j) map.y.push_back(1.0 + j);
  map.z.resize(30, 20);
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 20; ++j) map.z(i, j) = std::exp(-map.x[i] * map.y[j] / 5.0);
  }
  map.z(3, 4) = std::numeric_limits<double>::quiet_NaN();
  Series boundary = Line("boundary", 10.0, 5.0);
  boundary.x = {0.1, 1.5};
  boundary.y = {15.0, 3.0};
  map.overlays.push_back(boundary);
  RenderFigure(map, dir_.path() / "uniform");
  ExpectPng(dir_.path() / "uniform.png");
  ExpectSvg(dir_.path() / "uniform.svg");

  map.log_y = true;  // non-uniform on a log axis: pm3d
  map.log_z = true;
  RenderFigure(map, dir_.path() / "logarithmic");
  ExpectPng(dir_.path() / "logarithmic.png");
  EXPECT_EQ(dir_.Entries(), (std::vector<std::string>{"logarithmic.png", "logarithmic.svg",
                                                      "uniform.png", "uniform.svg"}));
}

TEST_F(GnuplotFigureTest, MultiPanelFigureRenders) {
  MultiPanelFigure figure;
  figure.title = "platoon";
  figure.columns = 2;
  for (int k = 0; k < 3; ++k) {
    Figure panel;
    panel.title = "t = " + std::to_string(k);
    panel.series.push_back(Line("car 1", 1.0 + k, 0.0));
    panel.series.push_back(Line("car 2", 1.0, 0.5 * k));
    panel.log_y = k == 2;
    if (k == 2) panel.series[0].y[0] = 1e-3;  // log axis: keep values positive
    figure.panels.push_back(panel);
  }
  figure.panels[2].series[1].y[0] = 1e-3;
  RenderFigure(figure, dir_.path() / "panels");
  ExpectPng(dir_.path() / "panels.png");
  ExpectSvg(dir_.path() / "panels.svg");
}

// A run that stopped at its start has one sample and NaN rates, and its
// unstable case's |y| is zero: a chart with no plottable point renders (empty, with a note)
// instead of failing with gnuplot's "all points y value undefined".
TEST_F(GnuplotFigureTest, ChartWithNothingToPlotRendersEmpty) {
  Figure figure;
  figure.title = "stopped at t = 0";
  figure.log_y = true;
  Series nan_rate;
  nan_rate.label = "rate";
  nan_rate.x = {0.0};
  nan_rate.y = {std::nan("")};
  Series zero_magnitude;
  zero_magnitude.label = "|y|";
  zero_magnitude.x = {0.0, 0.01};
  zero_magnitude.y = {0.0, 0.0};
  figure.series = {nan_rate, zero_magnitude};
  RenderFigure(figure, dir_.path() / "empty");
  ExpectPng(dir_.path() / "empty.png");
  ExpectSvg(dir_.path() / "empty.svg");
  MultiPanelFigure panels;
  Figure fine;
  fine.series.push_back(Line("car 1", 1.0, 0.0));
  panels.panels = {figure, fine};
  RenderFigure(panels, dir_.path() / "panels_empty");
  ExpectPng(dir_.path() / "panels_empty.png");
}

// A run with alpha = 1e308 stops at its first sample with an input rate near the top of the
// double range: gnuplot takes such numbers for undefined ("all points y value undefined").
// They are drawn as missing: the chart renders, empty with its note, or with the other points.
TEST_F(GnuplotFigureTest, NumbersBeyondWhatGnuplotScalesAreMissingNotAnError) {
  Figure figure;
  Series rate;
  rate.label = "u'1";
  rate.x = {0.0};
  rate.y = {1.7e308};
  figure.series = {rate};
  RenderFigure(figure, dir_.path() / "huge");
  ExpectPng(dir_.path() / "huge.png");
  figure.series.front().x = {0.0, 0.01, 0.02};
  figure.series.front().y = {1.0, 2.0, -1.7e308};
  RenderFigure(figure, dir_.path() / "huge_and_finite");
  ExpectPng(dir_.path() / "huge_and_finite.png");
}

TEST_F(GnuplotFigureTest, ReplacesExistingOutputs) {
  std::ofstream(dir_.path() / "figure.png") << "old";
  Figure figure;
  figure.series.push_back(Line("a", 1.0, 0.0));
  RenderFigure(figure, dir_.path() / "figure");
  ExpectPng(dir_.path() / "figure.png");
}

TEST(GnuplotFigureErrorTest, MissingGnuplotIsAClearError) {
  ScratchDirectory dir;
  Figure figure;
  figure.series.push_back(Line("a", 1.0, 0.0));
  RenderOptions options;
  options.gnuplot = "lookahead-no-such-gnuplot-executable";
  EXPECT_FALSE(GnuplotAvailable(options.gnuplot));
  try {
    RenderFigure(figure, dir.path() / "figure", options);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "gnuplot not found: apt-get install gnuplot-nox");
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(GnuplotFigureErrorTest, FailingGnuplotThrowsAndLeavesNoFiles) {
  ScratchDirectory dir;
  Figure figure;
  figure.series.push_back(Line("a", 1.0, 0.0));
  RenderOptions options;
  options.gnuplot = "false";  // coreutils: exits with status 1, writes nothing
  try {
    RenderFigure(figure, dir.path() / "figure", options);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("exit status 1"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(GnuplotFigureErrorTest, InvalidDescriptionsAreInvalidArguments) {
  ScratchDirectory dir;
  const auto stem = dir.path() / "figure";
  Figure empty;
  EXPECT_THROW(RenderFigure(empty, stem), std::invalid_argument);
  Figure mismatch;
  mismatch.series.push_back(Line("a", 1.0, 0.0));
  mismatch.series[0].y.pop_back();
  EXPECT_THROW(RenderFigure(mismatch, stem), std::invalid_argument);
  Figure style;
  style.series.push_back(Line("a", 1.0, 0.0));
  style.series[0].style = "bars";
  EXPECT_THROW(RenderFigure(style, stem), std::invalid_argument);
  style.series[0].style = "lines";
  style.series[0].color = "red";
  EXPECT_THROW(RenderFigure(style, stem), std::invalid_argument);
  Figure range;
  range.series.push_back(Line("a", 1.0, 0.0));
  range.x_range = AxisRange{1.0, 1.0};
  EXPECT_THROW(RenderFigure(range, stem), std::invalid_argument);
  range.x_range = AxisRange{0.0, 1.0};
  range.log_x = true;
  EXPECT_THROW(RenderFigure(range, stem), std::invalid_argument);

  HeatMap map;
  map.x = {0.0, 1.0};
  map.y = {0.0, 1.0, 2.0};
  map.z = Matrix::Zero(3, 2);  // transposed
  EXPECT_THROW(RenderFigure(map, stem), std::invalid_argument);
  map.z = Matrix::Zero(2, 3);
  map.y = {0.0, 2.0, 1.0};  // not increasing
  EXPECT_THROW(RenderFigure(map, stem), std::invalid_argument);
  MultiPanelFigure panels;
  EXPECT_THROW(RenderFigure(panels, stem), std::invalid_argument);
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(ChooseLegendPositionTest, PicksACornerNoCurveCrosses) {
  Figure figure;
  figure.series.push_back(Line("rising", 1.0, 0.0));  // crosses bottom left and top right
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kTopLeft);
  figure.series[0] = Line("falling", -1.0, 1.0);  // crosses top left and bottom right
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kTopRight);
  // A sparse line (two points) through the top right corner still counts as crossing it.
  figure.series[0] = Line("sparse", 1.0, 0.0, 2);
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kTopLeft);
}

TEST(ChooseLegendPositionTest, GoesOutsideWhenEveryCornerIsCrossed) {
  Figure figure;
  figure.series.push_back(Line("top", 0.0, 1.0));
  figure.series.push_back(Line("bottom", 0.0, 0.0));
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kOutsideRight);
}

TEST(ChooseLegendPositionTest, HiddenWithoutLabelsAndExplicitPositionsKept) {
  Figure figure;
  figure.series.push_back(Line("", 1.0, 0.0));
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kHidden);
  figure.legend = LegendPosition::kBottomRight;
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kBottomRight);
}

// A long case label: the title is wrapped to the canvas in at most kMaxTitleLines lines, a long
// first line shortened in its middle so that its end (what the figure shows) and the notes
// after it stay; a legend entry is cut in its middle; both are what the script draws.
TEST(FitTitleTest, LongTitlesWrapToTheCanvasAndKeepTheirEndsAndNotes) {
  EXPECT_EQ(FitTitle("short title", 1000, 14), "short title");
  const std::string label(200, 'w');
  const std::string words = [] {
    std::string text;
    for (int i = 0; i < 40; ++i) text += "word" + std::to_string(i) + " ";
    return text;
  }();
  for (const std::string& title :
       {label + ": tracking error", words + ": tracking error", std::string(5000, 'z') + ": g"}) {
    const std::string fitted = FitTitle(title + "\nnote one", 1000, 14);
    std::size_t lines = 1;
    std::size_t start = 0;
    for (std::size_t end; (end = fitted.find('\n', start)) != std::string::npos; start = end + 1) {
      EXPECT_LE(end - start, 0.9 * 1000 / (0.72 * 14) + 3) << fitted;  // "…" is 3 bytes
      ++lines;
    }
    EXPECT_LE(lines, static_cast<std::size_t>(kMaxTitleLines)) << fitted;
    EXPECT_NE(fitted.find("note one"), std::string::npos) << fitted;
    EXPECT_EQ(fitted.substr(0, 3), title.substr(0, 3)) << fitted;
  }
  EXPECT_NE(FitTitle(std::string(5000, 'z') + ": work-precision of g", 1000, 14)
                .find(": work-precision of g"),
            std::string::npos);
}

TEST(FitTitleTest, LegendLabelsAreCutInTheirMiddle) {
  EXPECT_EQ(ShortenLegendLabel("lookahead rk4 100 steps"), "lookahead rk4 100 steps");
  const std::string label = std::string(5000, 'c') + " | lookahead rk4 100 steps";
  const std::string shortened = ShortenLegendLabel(label);
  EXPECT_LE(shortened.size(), kMaxLegendLabelLength + 2);  // "…" is 3 bytes, one character
  EXPECT_NE(shortened.find("\u2026"), std::string::npos);
  EXPECT_EQ(shortened.substr(shortened.size() - 10), label.substr(label.size() - 10));
  // UTF-8 is cut between characters, never inside one.
  const std::string alphas = ShortenLegendLabel(std::string(100, 'a') + "\u03b1\u03b1\u03b1", 8);
  EXPECT_EQ(alphas, "aaa\u2026a\u03b1\u03b1\u03b1");
}

// Long legend entries beside the plot would squeeze it into a strip: an explicit
// kOutsideRight goes below instead; short ones stay beside it.
TEST(ChooseLegendPositionTest, ALegendTooWideToGoBesideThePlotGoesBelow) {
  Figure figure;
  figure.legend = LegendPosition::kOutsideRight;
  figure.series.push_back(Line("short", 1.0, 0.0));
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kOutsideRight);
  figure.series.push_back(Line(std::string(200, 'l'), 1.0, 0.0));
  EXPECT_EQ(ChooseLegendPosition(figure), LegendPosition::kBelow);
}

// The script of a chart with nothing to draw shows the figure's own note, wrapped, and the
// fitted title.
TEST_F(GnuplotFigureTest, AnEmptyChartShowsItsNoteAndAFittedTitle) {
  Figure figure;
  figure.title = std::string(300, 't') + ": tracking error";
  figure.log_y = true;
  figure.empty_note = "every error is 0";
  Series zero;
  zero.label = std::string(300, 'l');
  zero.x = {0.0, 1.0};
  zero.y = {0.0, 0.0};
  figure.series = {zero};
  RenderOptions options;
  options.keep_script = true;
  RenderFigure(figure, dir_.path() / "zero", options);
  ExpectPng(dir_.path() / "zero.png");
  const std::string script = ReadFile(dir_.path() / "zero.gp");
  EXPECT_NE(script.find("set label 1 \"every error is 0\""), std::string::npos) << script;
  EXPECT_NE(script.find("set title \"" + FitTitle(figure.title, 1000, 14).substr(0, 20)),
            std::string::npos);
  EXPECT_EQ(script.find(std::string(120, 't')), std::string::npos) << "title not wrapped";
  EXPECT_EQ(script.find(std::string(100, 'l')), std::string::npos) << "legend entry not cut";
}

TEST(QuoteGnuplotStringTest, EscapesQuotesBackslashesAndLineBreaks) {
  EXPECT_EQ(QuoteGnuplotString("plain"), "\"plain\"");
  EXPECT_EQ(QuoteGnuplotString("a \"b\" c\\d"), "\"a \\\"b\\\" c\\\\d\"");
  EXPECT_EQ(QuoteGnuplotString("one\ntwo\r"), "\"one\\ntwo\"");
}

}  // namespace
}  // namespace lookahead
