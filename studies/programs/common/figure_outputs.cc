#include "programs/common/figure_outputs.h"

#include <iostream>
#include <utility>

namespace lookahead {

FigureOutputs::FigureOutputs(std::string study, std::filesystem::path out)
    : study_(std::move(study)), out_(std::move(out)) {}

void FigureOutputs::Failed(const std::string& stem, const std::string& why) {
  // gnuplot's messages may run over several lines: the first says what went wrong.
  const std::string first_line = why.substr(0, why.find('\n'));
  std::cerr << study_ << ": figure " << stem << " not drawn (the results are written): "
            << first_line << "\n";
  not_drawn_[stem] = first_line;
}

}  // namespace lookahead
