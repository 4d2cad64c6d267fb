#pragma once
/// @file
/// The figures of a case-file program, rendered so that a figure that cannot be drawn never
/// loses the run's computed results: the failure is said on stderr and in summary.json, the
/// other outputs are written as usual.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lookahead/io/gnuplot_figure.h"

namespace lookahead {

/// Renders figures into one output directory and remembers which were drawn.
class FigureOutputs {
 public:
  /// @param study the program's name (prefix of the stderr lines); @param out the directory.
  FigureOutputs(std::string study, std::filesystem::path out);

  /// Renders `figure` (a Figure, HeatMap or MultiPanelFigure) to <out>/<stem>.png/.svg. When
  /// gnuplot or the description fails, prints "<study>: figure <stem> not drawn: <why>" on
  /// stderr and records it (NotDrawnJson) instead of throwing. @returns true when drawn.
  template <class FigureKind>
  bool Render(const FigureKind& figure, const std::string& stem,
              const RenderOptions& options = {}) {
    try {
      RenderFigure(figure, out_ / stem, options);
    } catch (const std::exception& error) {
      Failed(stem, error.what());
      return false;
    }
    drawn_.push_back(stem);
    return true;
  }

  /// The stems drawn, in order (for OutputFilesJson).
  const std::vector<std::string>& drawn() const { return drawn_; }
  /// {"<stem>": "<why>", ...}: the figures not drawn (an empty object when all were).
  const nlohmann::json& NotDrawnJson() const { return not_drawn_; }

 private:
  void Failed(const std::string& stem, const std::string& why);

  std::string study_;
  std::filesystem::path out_;
  std::vector<std::string> drawn_;
  nlohmann::json not_drawn_ = nlohmann::json::object();
};

}  // namespace lookahead
