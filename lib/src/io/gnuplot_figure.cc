#include "lookahead/io/gnuplot_figure.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "lookahead/core/validation.h"
#include "lookahead/io/atomic_file.h"
#include "lookahead/io/csv_table.h"

extern char** environ;

namespace lookahead {
namespace {

constexpr const char* kNotFound = "gnuplot not found: apt-get install gnuplot-nox";

// Okabe-Ito colour-blind-safe colours (yellow replaced by a dark red), for lines on white.
constexpr std::array<const char*, 8> kLineColors = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                    "#E69F00", "#56B4E9", "#000000", "#8B0000"};
// Colours that stand out on the viridis map (dark blue to yellow) and on the white legend.
constexpr std::array<const char*, 4> kOverlayColors = {"#E41A1C", "#000000", "#FF7F00",
                                                       "#F781BF"};
// Filled circle, square, triangle, diamond, then open ones.
constexpr std::array<int, 8> kPointTypes = {7, 5, 9, 13, 6, 4, 8, 12};
constexpr int kDashTypes = 5;

// ----------------------------------------------------------------------------------- checks

void CheckRange(const std::string& context, const char* name, const std::optional<AxisRange>& range,
                bool log_axis) {
  if (!range) return;
  RequireFinite(context, std::string(name) + ".min", range->min);
  RequireFinite(context, std::string(name) + ".max", range->max);
  if (!(range->min < range->max)) {
    ThrowInvalidArgument(context, name,
                         "[" + FormatCsvNumber(range->min) + ", " + FormatCsvNumber(range->max) + "]",
                         "an interval with min < max");
  }
  if (log_axis && !(range->min > 0.0)) {
    ThrowInvalidArgument(context, std::string(name) + ".min", FormatCsvNumber(range->min),
                         "> 0 on a log axis");
  }
}

bool IsHexColor(const std::string& color) {
  if (color.size() != 7 || color[0] != '#') return false;
  return std::all_of(color.begin() + 1, color.end(),
                     [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; });
}

bool IsKnownStyle(const std::string& style) {
  for (const char* known :
       {"lines", "dashed", "dotted", "dashdot", "points", "linespoints", "steps"}) {
    if (style == known) return true;
  }
  return false;
}

void CheckSeries(const std::string& context, const Series& series, std::size_t index) {
  const std::string name = "series[" + std::to_string(index) + "]";
  if (series.x.empty()) ThrowInvalidArgument(context, name + ".x size", "0", ">= 1");
  RequireDimension(context, name + ".y", static_cast<Eigen::Index>(series.y.size()),
                   static_cast<Eigen::Index>(series.x.size()));
  if (!IsKnownStyle(series.style)) {
    ThrowInvalidArgument(context, name + ".style", "\"" + series.style + "\"",
                         "one of lines, dashed, dotted, dashdot, points, linespoints, steps");
  }
  if (!series.color.empty() && !IsHexColor(series.color)) {
    ThrowInvalidArgument(context, name + ".color", "\"" + series.color + "\"",
                         "empty or \"#rrggbb\"");
  }
  RequirePositive(context, name + ".line_width", series.line_width);
}

void CheckFigure(const Figure& figure, const std::string& context) {
  if (figure.series.empty()) ThrowInvalidArgument(context, "series size", "0", ">= 1");
  for (std::size_t i = 0; i < figure.series.size(); ++i) CheckSeries(context, figure.series[i], i);
  CheckRange(context, "x_range", figure.x_range, figure.log_x);
  CheckRange(context, "y_range", figure.y_range, figure.log_y);
}

void CheckGrid(const std::string& context, const char* name, const std::vector<double>& grid,
               bool log_axis) {
  if (grid.size() < 2) {
    ThrowInvalidArgument(context, std::string(name) + " size", std::to_string(grid.size()), ">= 2");
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const std::string entry = std::string(name) + "[" + std::to_string(i) + "]";
    RequireFinite(context, entry, grid[i]);
    if (log_axis && !(grid[i] > 0.0)) {
      ThrowInvalidArgument(context, entry, FormatCsvNumber(grid[i]), "> 0 on a log axis");
    }
    if (i > 0 && !(grid[i] > grid[i - 1])) {
      ThrowInvalidArgument(context, entry, FormatCsvNumber(grid[i]),
                           "> " + FormatCsvNumber(grid[i - 1]) + " (strictly increasing grid)");
    }
  }
}

void CheckOptions(const RenderOptions& options) {
  constexpr const char* kContext = "RenderOptions";
  if (options.width <= 0) ThrowInvalidArgument(kContext, "width", std::to_string(options.width), "> 0");
  if (options.height <= 0) {
    ThrowInvalidArgument(kContext, "height", std::to_string(options.height), "> 0");
  }
  if (options.font_size <= 0) {
    ThrowInvalidArgument(kContext, "font_size", std::to_string(options.font_size), "> 0");
  }
  if (!options.write_png && !options.write_svg) {
    ThrowInvalidArgument(kContext, "write_png, write_svg", "false, false", "at least one true");
  }
  if (options.gnuplot.empty()) ThrowInvalidArgument(kContext, "gnuplot", "\"\"", "non-empty");
}

// ------------------------------------------------------------------------------ text fitting

constexpr const char* kEllipsis = "\u2026";

// The byte offsets where the UTF-8 code points of `text` start, and text.size() at the end.
std::vector<std::size_t> CodePointStarts(std::string_view text) {
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) starts.push_back(i);
  }
  starts.push_back(text.size());
  return starts;
}

std::size_t CodePointCount(std::string_view text) { return CodePointStarts(text).size() - 1; }

// Greedy wrapping at spaces into lines of at most `width` code points; a longer word is broken.
std::vector<std::string> WrapLine(std::string_view text, std::size_t width) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t line_length = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view word = text.substr(start, end - start);
    start = end + 1;
    if (word.empty()) continue;
    while (CodePointCount(word) > width) {  // a word longer than a line: broken
      if (line_length > 0) lines.push_back(std::exchange(line, std::string()));
      line_length = 0;
      const std::size_t cut = CodePointStarts(word)[width];
      lines.emplace_back(word.substr(0, cut));
      word = word.substr(cut);
    }
    const std::size_t length = CodePointCount(word);
    if (line_length > 0 && line_length + 1 + length > width) {
      lines.push_back(std::exchange(line, std::string()));
      line_length = 0;
    }
    if (line_length > 0) {
      line += ' ';
      ++line_length;
    }
    line += word;
    line_length += length;
  }
  if (line_length > 0 || lines.empty()) lines.push_back(line);
  return lines;
}

// `text` cut in its middle to `length` code points, "…" standing for the cut.
std::string ShortenInTheMiddle(std::string_view text, std::size_t length) {
  const std::vector<std::size_t> starts = CodePointStarts(text);
  const std::size_t count = starts.size() - 1;
  if (count <= length) return std::string(text);
  if (length <= 1) return kEllipsis;
  const std::size_t head = (length - 1) / 2;
  const std::size_t tail = length - 1 - head;
  return std::string(text.substr(0, starts[head])) + kEllipsis +
         std::string(text.substr(starts[count - tail]));
}

// ------------------------------------------------------------------------------- script text

// gnuplot treats numbers near the top of the double range as undefined (its VERYLARGE is
// DBL_MAX / 2) and cannot autoscale an axis to them: beyond this they are drawn as missing.
constexpr double kMaxDrawable = 1e300;

bool Drawable(double value) { return std::isfinite(value) && std::abs(value) <= kMaxDrawable; }

std::string PlotNumber(double value) { return Drawable(value) ? FormatCsvNumber(value) : "NaN"; }

// Collects the inline data blocks $D0, $D1, ... of one script.
class DataBlocks {
 public:
  std::string AddSeries(const Series& series) {
    const std::string name = NextName();
    text_ += name + " << EOD\n";
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      text_ += PlotNumber(series.x[i]) + ' ' + PlotNumber(series.y[i]) + '\n';
    }
    text_ += "EOD\n";
    return name;
  }

  // One "x y z" line per grid point, a blank line after each x (gnuplot's grid format).
  std::string AddGrid(const HeatMap& map) {
    const std::string name = NextName();
    text_ += name + " << EOD\n";
    for (std::size_t i = 0; i < map.x.size(); ++i) {
      for (std::size_t j = 0; j < map.y.size(); ++j) {
        text_ += PlotNumber(map.x[i]) + ' ' + PlotNumber(map.y[j]) + ' ' +
                 PlotNumber(CellValue(map, i, j)) + '\n';
      }
      text_ += '\n';
    }
    text_ += "EOD\n";
    return name;
  }

  // One "x y x_low x_high y_low y_high z" box per cell with a drawable value; cells without
  // one are left out (blank). The edge vectors hold each cell's low edge and its (slightly
  // extended) high edge.
  std::string AddCells(const HeatMap& map, const std::vector<double>& x_edges,
                       const std::vector<double>& x_high, const std::vector<double>& y_edges,
                       const std::vector<double>& y_high) {
    const std::string name = NextName();
    text_ += name + " << EOD\n";
    for (std::size_t i = 0; i < map.x.size(); ++i) {
      for (std::size_t j = 0; j < map.y.size(); ++j) {
        const double z = CellValue(map, i, j);
        if (std::isnan(z)) continue;
        text_ += PlotNumber(map.x[i]) + ' ' + PlotNumber(map.y[j]) + ' ' + PlotNumber(x_edges[i]) +
                 ' ' + PlotNumber(x_high[i]) + ' ' + PlotNumber(y_edges[j]) + ' ' +
                 PlotNumber(y_high[j]) + ' ' + PlotNumber(z) + '\n';
      }
    }
    text_ += "EOD\n";
    return name;
  }

  const std::string& text() const { return text_; }

 private:
  std::string NextName() { return "$D" + std::to_string(count_++); }

  // The value to colour, NaN when the cell is left blank (non-finite, or <= 0 on a log scale).
  static double CellValue(const HeatMap& map, std::size_t i, std::size_t j) {
    const double z = map.z(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    if (!Drawable(z) || (map.log_z && !(z > 0.0))) return std::nan("");
    return z;
  }

  std::string text_;
  int count_ = 0;
};

std::string LegendCommand(LegendPosition position) {
  // Every attribute is set, since a multiplot panel inherits the previous panel's key.
  const char* common = " vertical Right noreverse maxrows auto maxcols auto spacing 1.15 samplen 3 "
                       "noopaque nobox\n";
  switch (position) {
    case LegendPosition::kTopRight: return std::string("set key inside top right") + common;
    case LegendPosition::kTopLeft: return std::string("set key inside top left") + common;
    case LegendPosition::kBottomRight: return std::string("set key inside bottom right") + common;
    case LegendPosition::kBottomLeft: return std::string("set key inside bottom left") + common;
    case LegendPosition::kOutsideRight: return std::string("set key outside right top") + common;
    case LegendPosition::kBelow:
      return "set key below horizontal Right noreverse maxrows auto maxcols auto spacing 1.15 "
             "samplen 3 noopaque nobox\n";
    case LegendPosition::kHidden:
    case LegendPosition::kAuto: break;
  }
  return "unset key\n";
}

std::string AxisCommands(const char* axis, bool log_axis, const std::optional<AxisRange>& range) {
  std::string out;
  // A log axis gets decade labels "1e+20": gnuplot 5.4's "% h" prints them as "%f" under
  // pngcairo noenhanced ("100000000000000000000.000000").
  out += log_axis ? std::string("set logscale ") + axis + " 10\nset format " + axis +
                        " \"%.0e\"\n"
                  : std::string("unset logscale ") + axis + "\n";
  if (range) {
    out += std::string("set ") + axis + "range [" + PlotNumber(range->min) + ":" +
           PlotNumber(range->max) + "]\n";
  } else {
    out += std::string("set autoscale ") + axis + "\n";
  }
  return out;
}

// Title (fitted to a canvas `width` pixels wide) and axis labels.
std::string Labels(const std::string& title, const std::string& x_label,
                   const std::string& y_label, int width, int font_size) {
  return "set title " + QuoteGnuplotString(FitTitle(title, width, font_size)) + "\nset xlabel " +
         QuoteGnuplotString(x_label) + "\nset ylabel " + QuoteGnuplotString(y_label) + "\n";
}

// The dash type of a series: fixed by its style, or the next one in turn for an automatic style
// when `vary` (counting only such series, so the first of them is solid).
int AutomaticDash(const Series& series, bool vary, int& automatic_index) {
  if (series.style == "dashed") return 2;
  if (series.style == "dotted") return 3;
  if (series.style == "dashdot") return 4;
  if (series.style == "points" || !vary) return 1;
  return (automatic_index++ % kDashTypes) + 1;
}

// The plot clause of one series: data, style, colour, dash and point type, legend title.
std::string SeriesClause(const std::string& block, const Series& series, std::size_t index,
                         int dash, bool overlay) {
  const std::string color =
      !series.color.empty() ? series.color
      : overlay             ? kOverlayColors[index % kOverlayColors.size()]
                            : kLineColors[index % kLineColors.size()];
  const int point = kPointTypes[index % kPointTypes.size()];
  const std::string width = PlotNumber(series.line_width);
  std::string with;
  if (series.style == "points") {
    with = "points pt " + std::to_string(point) + " ps 1.3";
  } else if (series.style == "linespoints") {
    with = "linespoints lw " + width + " dt " + std::to_string(dash) + " pt " +
           std::to_string(point) + " ps 1.3";
  } else if (series.style == "steps") {
    with = "steps lw " + width + " dt " + std::to_string(dash);
  } else {
    with = "lines lw " + width + " dt " + std::to_string(dash);
  }
  const std::string title = series.label.empty()
                                ? std::string("notitle")
                                : "title " + QuoteGnuplotString(ShortenLegendLabel(series.label));
  return block + " using 1:2 with " + with + " lc rgb \"" + color + "\" " + title;
}

// True when some point of some series is drawable (finite, within kMaxDrawable, and > 0 on a
// log axis): gnuplot refuses a plot without one ("all points y value undefined").
bool HasPlottablePoint(const Figure& figure) {
  auto valid = [](double value, bool log_axis) {
    return Drawable(value) && (!log_axis || value > 0.0);
  };
  for (const Series& series : figure.series) {
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (valid(series.x[i], figure.log_x) && valid(series.y[i], figure.log_y)) return true;
    }
  }
  return false;
}

// The range drawn for an axis of a chart with nothing to plot: the given one, else [1, 10] on a
// log axis and [0, 1] on a linear one.
AxisRange EmptyChartRange(const std::optional<AxisRange>& range, bool log_axis) {
  if (range) return *range;
  return log_axis ? AxisRange{1.0, 10.0} : AxisRange{0.0, 1.0};
}

// The x range of a chart with nothing to plot: the given one, else the span of the drawable x
// values (the run's time axis), else EmptyChartRange.
AxisRange EmptyChartXRange(const Figure& figure) {
  if (figure.x_range) return *figure.x_range;
  double low = INFINITY;
  double high = -INFINITY;
  for (const Series& series : figure.series) {
    for (const double x : series.x) {
      if (!Drawable(x) || (figure.log_x && !(x > 0.0))) continue;
      low = std::min(low, x);
      high = std::max(high, x);
    }
  }
  if (low < high) return {low, high};
  return EmptyChartRange(std::nullopt, figure.log_x);
}

// Self-contained commands for one line chart: every setting a previous panel may have changed
// is set again, so panels of a multiplot do not inherit each other's axes. A chart with no
// plottable point (a run that stopped at its start) is drawn empty, with its legend and the
// note "no finite values to plot", instead of failing.
std::string FigureCommands(const Figure& figure, LegendPosition legend,
                           const RenderOptions& options, DataBlocks& blocks) {
  const bool empty = !HasPlottablePoint(figure);
  std::string out =
      Labels(figure.title, figure.x_label, figure.y_label, options.width, options.font_size);
  out += "unset colorbox\nset tics in\nset format x \"% h\"\nset format y \"% h\"\n";
  const AxisRange x_empty = EmptyChartXRange(figure);
  const AxisRange y_empty = EmptyChartRange(figure.y_range, figure.log_y);
  out += AxisCommands("x", figure.log_x, empty ? std::optional<AxisRange>(x_empty) : figure.x_range);
  out += AxisCommands("y", figure.log_y, empty ? std::optional<AxisRange>(y_empty) : figure.y_range);
  const std::string note = figure.empty_note.empty()
                               ? "no finite values to plot (or none within 1e300)"
                               : figure.empty_note;
  // The note wrapped to about 80% of the canvas.
  out += empty ? "set label 1 " + QuoteGnuplotString(FitTitle(note, options.width * 4 / 5,
                                                              options.font_size)) +
                     " at graph 0.5, 0.5 center front\n"
               : "unset label 1\n";
  out += figure.grid ? "set grid xtics ytics lc rgb \"#cccccc\" lw 1 dt 1\n" : "unset grid\n";
  out += figure.equal_aspect ? "set size ratio -1\n" : "set size noratio\n";
  out += LegendCommand(legend);
  std::vector<std::string> clauses;
  int dash_index = 0;
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const Series& series = figure.series[i];
    clauses.push_back(SeriesClause(blocks.AddSeries(series), series, i,
                                   AutomaticDash(series, figure.vary_dash_types, dash_index),
                                   false));
  }
  // Something gnuplot can draw: an invisible (background-coloured) line inside the range.
  if (empty) {
    const double middle = figure.log_y ? std::sqrt(y_empty.min * y_empty.max)
                                       : 0.5 * (y_empty.min + y_empty.max);
    clauses.push_back(PlotNumber(middle) + " with lines lc rgb \"#ffffff\" notitle");
  }
  out += "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) {
    out += (i == 0 ? "" : ", \\\n     ") + clauses[i];
  }
  out += "\n";
  return out;
}

bool IsUniform(const std::vector<double>& grid) {
  const double step = (grid.back() - grid.front()) / static_cast<double>(grid.size() - 1);
  for (std::size_t i = 1; i < grid.size(); ++i) {
    // 1e-6 of a step: linspace rounding is ~1e-15 of the span, a deliberately non-uniform grid
    // differs by far more.
    if (std::abs((grid[i] - grid[i - 1]) - step) > 1e-6 * step) return false;
  }
  return true;
}

// Cell edges around grid points: midpoints between neighbours, half a spacing beyond the ends;
// on a log axis in log10 coordinates (geometric midpoints).
std::vector<double> CellEdges(const std::vector<double>& grid, bool log_axis) {
  std::vector<double> c(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) c[i] = log_axis ? std::log10(grid[i]) : grid[i];
  std::vector<double> edges(grid.size() + 1);
  edges.front() = c[0] - 0.5 * (c[1] - c[0]);
  for (std::size_t i = 1; i < c.size(); ++i) edges[i] = 0.5 * (c[i - 1] + c[i]);
  edges.back() = c.back() + 0.5 * (c.back() - c[c.size() - 2]);
  if (log_axis) {
    for (double& edge : edges) edge = std::pow(10.0, edge);
  }
  return edges;
}

// A uniform grid on linear axes is an image (gnuplot centres a pixel on each point); otherwise
// every cell is a filled box (boxxyerror), which allows non-uniform grids and log axes. Either
// way the plot is 2D, so overlays and the legend behave as in a line chart.
// The high edge of each cell moved up by `pixels` screen pixels (estimated for a plot area of
// `plot_pixels`), so that a box overlaps its successor, which is drawn after it: this hides the
// hairline seams that antialiasing leaves between abutting filled boxes.
std::vector<double> ExtendedHighEdges(const std::vector<double>& edges, bool log_axis,
                                      double plot_pixels, double pixels) {
  auto to_axis = [log_axis](double v) { return log_axis ? std::log10(v) : v; };
  auto from_axis = [log_axis](double v) { return log_axis ? std::pow(10.0, v) : v; };
  const double pad = pixels * (to_axis(edges.back()) - to_axis(edges.front())) / plot_pixels;
  std::vector<double> high(edges.size() - 1);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) high[i] = from_axis(to_axis(edges[i + 1]) + pad);
  return high;
}

std::string HeatMapCommands(const HeatMap& map, const RenderOptions& options,
                            DataBlocks& blocks) {
  const bool image = !map.log_x && !map.log_y && IsUniform(map.x) && IsUniform(map.y);
  std::string out = Labels(map.title, map.x_label, map.y_label, options.width, options.font_size);
  out += "set cblabel " + QuoteGnuplotString(map.colorbar_label) + "\n";
  out += "set colorbox\nset tics out\nunset grid\n";
  out += "set format x \"% h\"\nset format y \"% h\"\nset format cb \"% h\"\n";
  // Viridis: perceptually uniform and readable in grey.
  out += "set palette defined (0 \"#440154\", 1 \"#3B528B\", 2 \"#21918C\", 3 \"#5EC962\", "
         "4 \"#FDE725\")\n";
  const std::vector<double> x_edges = CellEdges(map.x, map.log_x);
  const std::vector<double> y_edges = CellEdges(map.y, map.log_y);
  // The axes span the cells exactly.
  out += AxisCommands("x", map.log_x, AxisRange{x_edges.front(), x_edges.back()});
  out += AxisCommands("y", map.log_y, AxisRange{y_edges.front(), y_edges.back()});
  out += map.log_z ? "set logscale cb 10\nset format cb \"%.0e\"\n" : "unset logscale cb\n";
  out += map.z_range ? "set cbrange [" + PlotNumber(map.z_range->min) + ":" +
                           PlotNumber(map.z_range->max) + "]\n"
                     : std::string("set autoscale cb\n");
  out += LegendCommand(map.legend == LegendPosition::kAuto ? LegendPosition::kBelow : map.legend);
  // The plot area is at least ~60% of the canvas (margins, colour box): 1.5 px of overlap at
  // that estimate is 1.5 to 2.5 px on the real plot, hidden under the next cell.
  const std::string cells =
      image ? blocks.AddGrid(map)
            : blocks.AddCells(map, x_edges,
                              ExtendedHighEdges(x_edges, map.log_x, 0.6 * options.width, 1.5),
                              y_edges,
                              ExtendedHighEdges(y_edges, map.log_y, 0.6 * options.height, 1.5));
  out += image ? "plot " + cells + " using 1:2:3 with image notitle"
               : "plot " + cells +
                     " using 1:2:3:4:5:6:7 with boxxyerror fs solid 1.0 noborder fc palette notitle";
  int dash_index = 0;
  for (std::size_t i = 0; i < map.overlays.size(); ++i) {
    out += ", \\\n     " + SeriesClause(blocks.AddSeries(map.overlays[i]), map.overlays[i], i,
                                         AutomaticDash(map.overlays[i], true, dash_index), true);
  }
  out += "\n";
  return out;
}

// -------------------------------------------------------------------------------- running

struct FigureOutput {
  std::filesystem::path final_path;
  std::filesystem::path temporary_path;
  std::string terminal;
};

std::filesystem::path WithSuffix(const std::filesystem::path& stem, const char* suffix) {
  std::filesystem::path path = stem;
  path += suffix;
  return path;
}

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs `gnuplot script` with stdin from /dev/null and stdout+stderr into `log`; returns the
// wait status. @throws std::runtime_error(kNotFound) if the executable cannot be started.
int RunGnuplot(const std::string& gnuplot, const std::vector<std::string>& arguments,
               const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> argv_storage = {gnuplot};
  argv_storage.insert(argv_storage.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& argument : argv_storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawn_error =
      posix_spawnp(&pid, gnuplot.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error == ENOENT || spawn_error == EACCES) throw std::runtime_error(kNotFound);
  if (spawn_error != 0) {
    throw std::runtime_error(std::string("Cannot start gnuplot: ") + std::strerror(spawn_error));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("waitpid(gnuplot) failed: ") + std::strerror(errno));
    }
  }
  // glibc reports a failed exec as exit status 127 of the child.
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && ReadWholeFile(log).empty()) {
    throw std::runtime_error(kNotFound);
  }
  return status;
}

std::string Script(const std::string& data, const std::string& commands,
                   const std::vector<FigureOutput>& outputs, bool temporary) {
  std::string script = "# Made by lookahead (gnuplot_figure.cc); data inline.\nset encoding utf8\n";
  script += data;
  for (const FigureOutput& output : outputs) {
    script += "set terminal " + output.terminal + "\n";
    script += "set output " +
              QuoteGnuplotString((temporary ? output.temporary_path : output.final_path).string()) +
              "\n";
    script += commands;
    script += "unset output\n";
  }
  return script;
}

void RemoveQuietly(const std::filesystem::path& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

// Writes the script, runs gnuplot, checks and renames the outputs into place.
void Render(const std::string& data, const std::string& commands, const std::filesystem::path& stem,
            const RenderOptions& options) {
  if (stem.filename().empty()) {
    throw std::invalid_argument("Invalid figure stem: stem = \"" + stem.string() +
                                "\"; must name a file");
  }
  const std::filesystem::path directory =
      stem.parent_path().empty() ? std::filesystem::path(".") : stem.parent_path();
  if (!std::filesystem::is_directory(directory)) {
    throw std::runtime_error("Cannot render " + stem.string() + ": directory " +
                             directory.string() + " does not exist");
  }
  const std::string font = "font \"sans," + std::to_string(options.font_size) + "\"";
  const std::string size = "size " + std::to_string(options.width) + "," +
                           std::to_string(options.height);
  std::vector<FigureOutput> outputs;
  if (options.write_png) {
    const auto path = WithSuffix(stem, ".png");
    outputs.push_back({path, MakeTemporaryPath(path),
                       "pngcairo " + size + " noenhanced " + font +
                           " linewidth 1 background \"#ffffff\""});
  }
  if (options.write_svg) {
    const auto path = WithSuffix(stem, ".svg");
    outputs.push_back({path, MakeTemporaryPath(path),
                       "svg " + size + " dynamic noenhanced " + font +
                           " linewidth 1 background \"#ffffff\""});
  }
  const std::filesystem::path script_path = MakeTemporaryPath(WithSuffix(stem, ".gp"));
  const std::filesystem::path log_path = MakeTemporaryPath(WithSuffix(stem, ".log"));
  auto cleanup = [&]() {
    RemoveQuietly(script_path);
    RemoveQuietly(log_path);
    for (const FigureOutput& output : outputs) RemoveQuietly(output.temporary_path);
  };
  try {
    WriteFileAtomically(script_path, Script(data, commands, outputs, true));
    const int status = RunGnuplot(options.gnuplot, {script_path.string()}, log_path);
    const std::string messages = ReadWholeFile(log_path);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      const std::string how = WIFEXITED(status)
                                  ? "exit status " + std::to_string(WEXITSTATUS(status))
                                  : "signal " + std::to_string(WTERMSIG(status));
      throw std::runtime_error("gnuplot failed rendering " + stem.string() + " (" + how +
                               "): " + messages);
    }
    for (const FigureOutput& output : outputs) {
      std::error_code error;
      const auto bytes = std::filesystem::file_size(output.temporary_path, error);
      if (error || bytes == 0) {
        throw std::runtime_error("gnuplot wrote no " + output.final_path.string() + ": " +
                                 messages);
      }
    }
    for (const FigureOutput& output : outputs) {
      std::error_code error;
      std::filesystem::rename(output.temporary_path, output.final_path, error);
      if (error) {
        throw std::runtime_error("Cannot write " + output.final_path.string() +
                                 ": rename from temporary failed: " + error.message());
      }
    }
    if (options.keep_script) {
      WriteFileAtomically(WithSuffix(stem, ".gp"), Script(data, commands, outputs, false));
    }
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
}

// ------------------------------------------------------------------------- legend placement

// A point in [0, 1]^2 plot coordinates.
struct Unit {
  double x;
  double y;
};

}  // namespace

std::string ShortenLegendLabel(std::string_view label, std::size_t max_length) {
  return ShortenInTheMiddle(label, max_length);
}

std::string FitTitle(std::string_view title, int width, int font_size) {
  const auto chars = static_cast<std::size_t>(
      std::max(20.0, 0.9 * width / (0.72 * std::max(1, font_size))));
  std::vector<std::string_view> paragraphs;
  for (std::size_t start = 0;;) {
    const std::size_t end = title.find('\n', start);
    paragraphs.push_back(title.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  // The lines after the first paragraph (notes), at most kMaxTitleLines - 1 of them.
  std::vector<std::string> rest;
  for (std::size_t p = 1; p < paragraphs.size(); ++p) {
    for (std::string& line : WrapLine(paragraphs[p], chars)) rest.push_back(std::move(line));
  }
  const auto max_rest = static_cast<std::size_t>(kMaxTitleLines - 1);
  if (rest.size() > max_rest) {
    rest.resize(max_rest);
    rest.back() = ShortenInTheMiddle(rest.back() + kEllipsis, chars);
  }
  // The first paragraph in the lines left, shortened in its middle until it wraps into them.
  const std::size_t budget = static_cast<std::size_t>(kMaxTitleLines) - rest.size();
  std::string first(paragraphs.front());
  std::vector<std::string> lines = WrapLine(first, chars);
  for (std::size_t length = budget * chars; lines.size() > budget && length > 1;) {
    first = ShortenInTheMiddle(paragraphs.front(), length);
    lines = WrapLine(first, chars);
    length -= std::max<std::size_t>(1, chars / 8);
  }
  std::string out;
  for (const std::vector<std::string>* part : {&lines, &rest}) {
    for (const std::string& line : *part) out += (out.empty() ? "" : "\n") + line;
  }
  return out;
}

std::string QuoteGnuplotString(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += ' ';
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      continue;
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

LegendPosition ChooseLegendPosition(const Figure& figure, const RenderOptions& options) {
  std::size_t entries = 0;
  std::size_t longest_label = 0;
  for (const Series& series : figure.series) {
    if (series.label.empty()) continue;
    ++entries;
    longest_label = std::max(longest_label, CodePointCount(ShortenLegendLabel(series.label)));
  }
  // Legend box as a fraction of the plot area: the plot area is the canvas less the margins
  // for tick labels, axis labels and title (about 10 and 8 font heights); a character is about
  // 0.55 font sizes wide, a legend line 1.3 font sizes high, the sample line 4 characters.
  const double font = options.font_size;
  const double plot_width = std::max(1.0, options.width - 10.0 * font);
  const double plot_height = std::max(1.0, options.height - 8.0 * font);
  const double box_width =
      std::min(1.0, (static_cast<double>(longest_label) + 7.0) * 0.55 * font / plot_width + 0.02);
  const double box_height =
      std::min(1.0, (static_cast<double>(entries) * 1.3 + 0.6) * font / plot_height + 0.02);
  if (figure.legend == LegendPosition::kOutsideRight && entries > 0 && box_width >= 0.3) {
    return LegendPosition::kBelow;  // beside the plot it would squeeze it into a strip
  }
  if (figure.legend != LegendPosition::kAuto) return figure.legend;
  if (entries == 0) return LegendPosition::kHidden;

  // Axis coordinates (log10 on a log axis); invalid points are skipped as gnuplot does.
  auto axis_value = [](double value, bool log_axis) {
    if (!Drawable(value) || (log_axis && !(value > 0.0))) return std::nan("");
    return log_axis ? std::log10(value) : value;
  };
  auto extent = [&](bool is_x) {
    const bool log_axis = is_x ? figure.log_x : figure.log_y;
    const auto& range = is_x ? figure.x_range : figure.y_range;
    if (range) return std::pair{axis_value(range->min, log_axis), axis_value(range->max, log_axis)};
    double low = INFINITY;
    double high = -INFINITY;
    for (const Series& series : figure.series) {
      for (const double v : is_x ? series.x : series.y) {
        const double a = axis_value(v, log_axis);
        if (std::isnan(a)) continue;
        low = std::min(low, a);
        high = std::max(high, a);
      }
    }
    if (!(low <= high)) return std::pair{0.0, 1.0};
    if (low == high) return std::pair{low - 1.0, high + 1.0};
    return std::pair{low, high};
  };
  const auto [x_low, x_high] = extent(true);
  const auto [y_low, y_high] = extent(false);


  struct Corner {
    LegendPosition position;
    double x0, y0;
    long long crossings = 0;
  };
  std::array<Corner, 4> corners = {Corner{LegendPosition::kTopRight, 1.0 - box_width, 1.0 - box_height},
                                   Corner{LegendPosition::kTopLeft, 0.0, 1.0 - box_height},
                                   Corner{LegendPosition::kBottomRight, 1.0 - box_width, 0.0},
                                   Corner{LegendPosition::kBottomLeft, 0.0, 0.0}};
  auto count = [&](Unit p) {
    for (Corner& corner : corners) {
      if (p.x >= corner.x0 && p.x <= corner.x0 + box_width && p.y >= corner.y0 &&
          p.y <= corner.y0 + box_height) {
        ++corner.crossings;
      }
    }
  };
  for (const Series& series : figure.series) {
    const bool joined = series.style != "points";
    bool have_previous = false;
    Unit previous{0.0, 0.0};
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      const double ax = axis_value(series.x[i], figure.log_x);
      const double ay = axis_value(series.y[i], figure.log_y);
      if (std::isnan(ax) || std::isnan(ay)) {
        have_previous = false;
        continue;
      }
      const Unit p{(ax - x_low) / (x_high - x_low), (ay - y_low) / (y_high - y_low)};
      if (joined && have_previous) {
        // Sample the segment every 1% of the plot so sparse lines through a corner count.
        const double length = std::hypot(p.x - previous.x, p.y - previous.y);
        const int pieces = static_cast<int>(std::min(1000.0, std::ceil(length / 0.01)));
        for (int k = 1; k < pieces; ++k) {
          const double s = static_cast<double>(k) / pieces;
          count({previous.x + s * (p.x - previous.x), previous.y + s * (p.y - previous.y)});
        }
      }
      count(p);
      previous = p;
      have_previous = true;
    }
  }
  for (const Corner& corner : corners) {
    if (corner.crossings == 0) return corner.position;
  }
  // Outside on the right costs the plot the legend's width: worth it only on a wide plot with
  // short labels; otherwise below (a narrow multiplot panel keeps its width).
  const bool wide = plot_width >= 600.0;
  return wide && box_width < 0.3 ? LegendPosition::kOutsideRight : LegendPosition::kBelow;
}

bool GnuplotAvailable(const std::string& gnuplot) {
  try {
    const std::filesystem::path log = MakeTemporaryPath(std::filesystem::temp_directory_path() /
                                                        "lookahead_gnuplot_probe");
    const int status = RunGnuplot(gnuplot, {"--version"}, log);
    RemoveQuietly(log);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  } catch (const std::exception&) {
    return false;
  }
}

void RenderFigure(const Figure& figure, const std::filesystem::path& stem,
                  const RenderOptions& options) {
  CheckOptions(options);
  CheckFigure(figure, "Figure");
  DataBlocks blocks;
  const std::string commands =
      FigureCommands(figure, ChooseLegendPosition(figure, options), options, blocks);
  Render(blocks.text(), commands, stem, options);
}

void RenderFigure(const HeatMap& heat_map, const std::filesystem::path& stem,
                  const RenderOptions& options) {
  constexpr const char* kContext = "HeatMap";
  CheckOptions(options);
  CheckGrid(kContext, "x", heat_map.x, heat_map.log_x);
  CheckGrid(kContext, "y", heat_map.y, heat_map.log_y);
  RequireShape(kContext, "z", heat_map.z, static_cast<Eigen::Index>(heat_map.x.size()),
               static_cast<Eigen::Index>(heat_map.y.size()));
  CheckRange(kContext, "z_range", heat_map.z_range, heat_map.log_z);
  for (std::size_t i = 0; i < heat_map.overlays.size(); ++i) {
    CheckSeries(kContext, heat_map.overlays[i], i);
  }
  DataBlocks blocks;
  const std::string commands = HeatMapCommands(heat_map, options, blocks);
  Render(blocks.text(), commands, stem, options);
}

void RenderFigure(const MultiPanelFigure& figure, const std::filesystem::path& stem,
                  const RenderOptions& options) {
  constexpr const char* kContext = "MultiPanelFigure";
  CheckOptions(options);
  if (figure.panels.empty()) ThrowInvalidArgument(kContext, "panels size", "0", ">= 1");
  if (figure.columns < 0) {
    ThrowInvalidArgument(kContext, "columns", std::to_string(figure.columns), ">= 0");
  }
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    CheckFigure(figure.panels[i], std::string(kContext) + " panel " + std::to_string(i));
  }
  const int panels = static_cast<int>(figure.panels.size());
  const int columns = figure.columns == 0 ? panels : std::min(figure.columns, panels);
  const int rows = (panels + columns - 1) / columns;
  DataBlocks blocks;
  std::string commands = "set multiplot layout " + std::to_string(rows) + "," +
                         std::to_string(columns) + " rowsfirst";
  if (!figure.title.empty()) {
    commands += " title " + QuoteGnuplotString(FitTitle(figure.title, options.width,
                                                        options.font_size));
  }
  commands += "\n";
  // Legends are placed per panel at the panel's size; if one automatic legend has to go outside,
  // all automatic ones go there, so that the panels' plot areas line up.
  RenderOptions panel_options = options;
  panel_options.width = options.width / columns;
  panel_options.height = options.height / rows;
  std::vector<LegendPosition> legends;
  std::optional<LegendPosition> outside;
  for (const Figure& panel : figure.panels) {
    legends.push_back(ChooseLegendPosition(panel, panel_options));
    const bool is_outside = legends.back() == LegendPosition::kOutsideRight ||
                            legends.back() == LegendPosition::kBelow;
    if (panel.legend == LegendPosition::kAuto && is_outside && !outside) outside = legends.back();
  }
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    const bool automatic = figure.panels[i].legend == LegendPosition::kAuto &&
                           legends[i] != LegendPosition::kHidden;
    commands += FigureCommands(figure.panels[i], automatic && outside ? *outside : legends[i],
                               panel_options, blocks);
  }
  commands += "unset multiplot\n";
  Render(blocks.text(), commands, stem, options);
}

}  // namespace lookahead
