// compare_case_summaries STUDY_SUMMARY.json TRACK_SUMMARY.json REL_TOL
//
// The one case of a `track` run (its "label") against the case of the same label in a paper
// study's summary.json: every metric of the study's shared set (error_integral, error_window,
// mean_abs_error, max_abs_output, final_output, final_state, diverged, divergence_time,
// peak_abs_input, peak_abs_input_rate) and the params that define the run (plant, T, alpha,
// alpha0, ramp_time, preview, loop_integrator, dt, lookahead_integrator, lookahead_steps,
// derivative_method, t_final, output_step, x0, u0). Numbers agree within
// REL_TOL * max(|a|, |b|) (both null, or equal, passes), everything else exactly. Prints each
// difference; exits 0 when all agree, 1 otherwise, 2 on unreadable input.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

using nlohmann::json;

int failures = 0;

void Compare(const json& study, const json& track, const std::string& path, double tolerance) {
  if (study.is_number() && track.is_number()) {
    const double a = study.get<double>(), b = track.get<double>();
    if (a == b || std::abs(a - b) <= tolerance * std::max(std::abs(a), std::abs(b))) return;
    std::cout << path << ": study " << a << ", track " << b << " (relative difference "
              << std::abs(a - b) / std::max(std::abs(a), std::abs(b)) << ")\n";
    ++failures;
  } else if (study.is_array() && track.is_array() && study.size() == track.size()) {
    for (std::size_t i = 0; i < study.size(); ++i) {
      Compare(study[i], track[i], path + "[" + std::to_string(i) + "]", tolerance);
    }
  } else if (study != track) {
    std::cout << path << ": study " << study.dump() << ", track " << track.dump() << "\n";
    ++failures;
  }
}

const json* FindCase(const json& summary, const std::string& label) {
  for (const json& c : summary.at("cases")) {
    if (c.value("label", "") == label) return &c;
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: compare_case_summaries STUDY_SUMMARY TRACK_SUMMARY REL_TOL\n";
    return 2;
  }
  json study, track;
  try {
    std::ifstream(argv[1]) >> study;
    std::ifstream(argv[2]) >> track;
  } catch (const std::exception& error) {
    std::cerr << "compare_case_summaries: cannot read input: " << error.what() << "\n";
    return 2;
  }
  const double tolerance = std::strtod(argv[3], nullptr);
  const json& track_case = track.at("cases").at(0);
  const std::string label = track_case.at("label").get<std::string>();
  const json* study_case = FindCase(study, label);
  if (!study_case) {
    std::cout << "no case \"" << label << "\" in " << argv[1] << "\n";
    return 1;
  }
  for (const char* key : {"error_integral", "error_window", "mean_abs_error", "max_abs_output",
                          "final_output", "final_state", "diverged", "divergence_time",
                          "peak_abs_input", "peak_abs_input_rate"}) {
    Compare(study_case->at("metrics").at(key), track_case.at("metrics").at(key),
            label + ": metrics." + key, tolerance);
  }
  for (const char* key : {"plant", "T", "alpha", "alpha0", "ramp_time", "preview",
                          "loop_integrator", "dt", "lookahead_integrator", "lookahead_steps",
                          "derivative_method", "t_final", "output_step", "x0", "u0"}) {
    const json& params = study_case->at("params");
    const json missing;
    Compare(params.contains(key) ? params.at(key) : missing,
            track_case.at("params").contains(key) ? track_case.at("params").at(key) : missing,
            label + ": params." + key, tolerance);
  }
  std::cout << label << ": " << (failures ? "DIFFERENT" : "agrees with the study") << "\n";
  return failures ? 1 : 0;
}
