#pragma once
/// @file
/// Figures described as plain data and rendered by gnuplot to PNG (pngcairo) and SVG: line
/// charts, heat maps with overlay curves, and several line charts side by side.
///
/// The data are passed inline to gnuplot ($DATA heredoc blocks in a script), the outputs are
/// written through temporary names and renamed on success, so a failed render leaves no
/// partial image. Texts are rendered literally (gnuplot's "noenhanced" mode: "x_1" is not a
/// subscript); use UTF-8 for symbols ("α", "Δt", "²"). Non-finite values are passed as NaN,
/// which gnuplot treats as missing: a line is interrupted there; a heat-map cell is left blank;
/// so are numbers beyond +-1e300 (gnuplot takes them for undefined and cannot scale an axis to
/// them), and a chart with nothing left to draw is drawn empty with a note.
/// Long texts are fitted to the canvas (FitTitle, ShortenLegendLabel): a title is wrapped at
/// spaces to the canvas width, at most kMaxTitleLines lines (a long first line shortened in
/// its middle), a legend entry cut in its middle to kMaxLegendLabelLength characters.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lookahead/core/types.h"

namespace lookahead {

/// Where the legend ("key") goes. kAuto picks an inside corner that no curve crosses
/// (estimated from the data), else puts the legend outside: to the right of a wide plot with
/// short labels, below otherwise (see ChooseLegendPosition).
enum class LegendPosition {
  kAuto,
  kTopRight,
  kTopLeft,
  kBottomRight,
  kBottomLeft,
  kOutsideRight,
  kBelow,
  kHidden,
};

/// A closed axis interval [min, max], min < max (both > 0 on a log axis).
struct AxisRange {
  /// The lower end.
  double min = 0.0;
  /// The upper end, > min.
  double max = 1.0;
};

/// One curve: y against x.
struct Series {
  std::string label;  ///< legend entry; empty: no entry
  /// The abscissae.
  std::vector<double> x;
  std::vector<double> y;  ///< same length as x, at least one point
  /// "lines" (solid, or a dash type per series index when Figure::vary_dash_types), "dashed",
  /// "dotted", "dashdot", "points", "linespoints", "steps".
  std::string style = "lines";
  /// "#rrggbb"; empty: the series index picks from a colour-blind-safe palette.
  std::string color;
  double line_width = 2.0;  ///< in gnuplot line-width units, > 0
};

/// A line chart.
struct Figure {
  /// The chart's title; may be empty.
  std::string title;
  /// The x axis label.
  std::string x_label;
  /// The y axis label.
  std::string y_label;
  std::vector<Series> series;  ///< at least one
  /// Logarithmic x axis (points with x <= 0 are not drawn).
  bool log_x = false;
  /// Logarithmic y axis (points with y <= 0 are not drawn).
  bool log_y = false;
  std::optional<AxisRange> x_range;  ///< absent: autoscale
  std::optional<AxisRange> y_range;  ///< absent: autoscale
  /// Where the legend goes (kAuto: a free corner, else outside).
  LegendPosition legend = LegendPosition::kAuto;
  /// Draw grid lines.
  bool grid = true;
  /// Series drawn with style "lines" get dash types 1 (solid), 2, 3, ... by index, so that
  /// cases are told apart in black-and-white print as well as by colour.
  bool vary_dash_types = true;
  /// One unit on x is as long as one unit on y (gnuplot "set size ratio -1"), e.g. for
  /// positions in the plane; the plot area shrinks in one direction to keep it.
  bool equal_aspect = false;
  /// The text in the middle of a chart with no point to draw; empty: "no finite values to
  /// plot (or none within 1e300)".
  std::string empty_note;
};

/// A colour map of z over an (x, y) grid, with optional curves on top (e.g. a stability
/// boundary). Each grid point is the centre of a cell reaching halfway to its neighbours (half a
/// spacing beyond the ends; geometric midpoints on a log axis), and the axes span the cells
/// exactly. A uniform grid on linear axes is drawn "with image", any other as one filled box per
/// cell. A cell whose z is not finite (or not > 0 with log_z) is left blank (white).
struct HeatMap {
  /// The map's title; may be empty.
  std::string title;
  /// The x axis label.
  std::string x_label;
  /// The y axis label.
  std::string y_label;
  /// The colour bar's label (z).
  std::string colorbar_label;
  std::vector<double> x;  ///< strictly increasing, at least 2 (> 0 on a log axis)
  std::vector<double> y;  ///< strictly increasing, at least 2 (> 0 on a log axis)
  Matrix z;               ///< z(i, j) is the value at (x[i], y[j]): x.size() x y.size()
  /// Logarithmic x axis.
  bool log_x = false;
  /// Logarithmic y axis.
  bool log_y = false;
  bool log_z = false;  ///< logarithmic colour scale (non-positive z left blank)
  std::optional<AxisRange> z_range;  ///< colour range; absent: autoscale
  std::vector<Series> overlays;      ///< curves drawn over the map (default colours contrast)
  LegendPosition legend = LegendPosition::kBelow;  ///< for the overlays' labels
};

/// Several line charts side by side (e.g. snapshots of a platoon at several times), in a grid
/// of `columns` columns filled row by row.
struct MultiPanelFigure {
  std::string title;  ///< over all panels; may be empty
  std::vector<Figure> panels;  ///< at least one
  int columns = 0;  ///< >= 1; 0: all panels in one row
};

/// Output settings shared by all figure kinds.
struct RenderOptions {
  int width = 1000;   ///< pixels (PNG) / points (SVG), > 0
  int height = 650;   ///< pixels (PNG) / points (SVG), > 0
  int font_size = 14;  ///< points, > 0
  /// Write `<stem>.png`.
  bool write_png = true;
  /// Write `<stem>.svg`.
  bool write_svg = true;
  /// The gnuplot executable, looked up on PATH unless it contains a '/'.
  std::string gnuplot = "gnuplot";
  /// Also write `<stem>.gp`: the script that made the figure, to edit and re-run by hand.
  bool keep_script = false;
};

/// True if `gnuplot` can be started (runs "gnuplot --version").
bool GnuplotAvailable(const std::string& gnuplot = "gnuplot");

/// Renders a line chart to `<stem>.png` and `<stem>.svg` (as selected in `options`). The
/// directory of `stem` must exist; existing files are replaced atomically.
/// @throws std::invalid_argument for an invalid description (empty series, length mismatch,
///         bad range, unknown style or colour);
///         std::runtime_error "gnuplot not found: apt-get install gnuplot-nox" when gnuplot
///         cannot be started, or with gnuplot's messages when it fails.
void RenderFigure(const Figure& figure, const std::filesystem::path& stem,
                  const RenderOptions& options = {});
/// Renders a heat map; as above. @throws std::invalid_argument also for grid/shape mismatch.
void RenderFigure(const HeatMap& heat_map, const std::filesystem::path& stem,
                  const RenderOptions& options = {});
/// Renders the panels with gnuplot's multiplot; as above.
void RenderFigure(const MultiPanelFigure& figure, const std::filesystem::path& stem,
                  const RenderOptions& options = {});

/// Resolves LegendPosition::kAuto for `figure` drawn at the size in `options`: the first of
/// top right, top left, bottom right, bottom left whose estimated legend box no curve crosses,
/// else kOutsideRight when the plot area is wide (>= 600 px) and the legend narrow (< 30% of
/// it), else kBelow; kHidden when no series has a label.
/// kOutsideRight asked for explicitly becomes kBelow when the legend would take 30% of the
/// plot's width or more (long labels would squeeze the plot into a strip).
/// Any other position is returned unchanged.
LegendPosition ChooseLegendPosition(const Figure& figure, const RenderOptions& options = {});

/// The most lines a title keeps (FitTitle).
inline constexpr int kMaxTitleLines = 4;
/// The longest legend entry drawn, in characters (ShortenLegendLabel).
inline constexpr std::size_t kMaxLegendLabelLength = 64;

/// `title` fitted to a canvas `width` pixels wide at `font_size` points: each of its lines
/// (split at '\n') wrapped at spaces to the characters that fit (90% of the width, a
/// character taken as 0.72 font sizes wide, with margin; a word longer than a line is
/// broken), then, beyond kMaxTitleLines lines in all, the first line's text shortened in its
/// middle ("…") until the lines fit. Lines joined by '\n'.
std::string FitTitle(std::string_view title, int width, int font_size);

/// `label` itself when at most `max_length` characters (UTF-8 code points), else its first
/// and last characters around "…", `max_length` in all: the start says what, the end what
/// differs.
std::string ShortenLegendLabel(std::string_view label,
                               std::size_t max_length = kMaxLegendLabelLength);

/// `text` as a double-quoted gnuplot string literal: backslash and double quote escaped, a line
/// break as "\n", other control characters dropped.
std::string QuoteGnuplotString(std::string_view text);

}  // namespace lookahead
