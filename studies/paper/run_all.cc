// The driver: runs every study with the paper's settings and writes the reproduction report.
//
// Runs, as child processes found next to this executable, position_ramp, position_sine,
// pendulum_constant, pendulum_sine, platoon, memoryless, stability_boundary,
// integrator_comparison, robustness, variants, nmpc_comparison (built with lookahead::nmpc)
// (and performance with --with-performance: it is
// long), each with --out OUT/<study> (plus --quick when given), its stdout saved to
// OUT/<study>/stdout.txt and its stderr (progress) passed through. Progress on stderr: "[run_all] 3/8 pendulum_constant
// ... done in 2.1 s". Then writes OUT/REPORT.md: every study's figures, its cases, and the
// paper's values (data/paper_values.csv) beside ours with a generated comparison and a note.
// Studies run --jobs at a time (default: the number of cores), the two longest started first,
// performance alone at the end. REPORT.md lists them in the order above.
// Run:    run_all [--out DIR] [--quick] [--with-performance] [--studies a,b] [--jobs N]
//         [--bin-dir DIR] [--paper-values FILE]
// Exit:   0 all studies ran; 1 a study is missing from the build directory or failed (the
//         report is still written for the others); 2 usage error (also a --paper-values file
//         that is missing or does not parse, found before any study runs).
// Each study runs as a child that dies with run_all (RunChildJobs), even of SIGKILL.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "paper/common/child_jobs.h"
#include "paper/common/paper_report.h"
#include "common/study_options.h"
#include "lookahead/io/atomic_file.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/io/output_listing.h"
#include "lookahead/version.h"

namespace {

using lookahead::StudyRecord;

const std::vector<std::string> kStudies{"position_ramp",      "position_sine",
                                        "pendulum_constant",  "pendulum_sine",
                                        "platoon",            "memoryless",
                                        "stability_boundary", "integrator_comparison",
                                        "robustness",         "variants",
#ifdef LOOKAHEAD_RUN_ALL_WITH_NMPC
                                        "nmpc_comparison",
#endif
                                        "performance"};

// Started first, because they take longest (in a fresh clone's run on 2 cores: 95 s, 33 s and
// 21 s): the others then fill the second core while nmpc_comparison runs.
const std::vector<std::string> kLongestStudies{"nmpc_comparison", "stability_boundary",
                                               "integrator_comparison"};

std::optional<nlohmann::json> ReadJson(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) return std::nullopt;
  try {
    nlohmann::json json;
    file >> json;
    return json;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The figures a study lists in summary["outputs"]["figures"], else every PNG in its directory.
std::vector<std::string> FindFigures(const StudyRecord& record,
                                     const std::filesystem::path& directory) {
  std::vector<std::string> figures;
  if (record.summary && record.summary->contains("outputs")) {
    const nlohmann::json& outputs = (*record.summary)["outputs"];
    if (outputs.contains("figures")) {
      for (const nlohmann::json& figure : outputs["figures"]) {
        if (figure.contains("png") && std::filesystem::exists(directory / figure["png"].get<std::string>())) {
          figures.push_back(record.directory + "/" + figure["png"].get<std::string>());
        }
      }
      return figures;
    }
  }
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.path().extension() == ".png") {
      figures.push_back(record.directory + "/" + entry.path().filename().string());
    }
  }
  std::sort(figures.begin(), figures.end());
  return figures;
}

std::string Seconds(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", seconds);
  return buffer;
}

// The command line of run_all.
struct RunnerOptions {
  std::string out = "results";
  bool quick = false;
  bool with_performance = false;
  std::vector<std::string> only;
  std::string bin_dir;
  int jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::string paper_values_path = std::string(LOOKAHEAD_DATA_DIR) + "/paper_values.csv";
};

// Parses the command line; returns the exit status when run_all must stop (help: 0, usage
// error: 2), nothing to go on.
std::optional<int> ParseArguments(int argc, char** argv, RunnerOptions& options) {
  CLI::App app{"Runs every study with the paper's settings and writes OUT/REPORT.md (the paper's "
               "values beside ours).",
               "run_all"};
  app.add_option("--out", options.out, "output directory; study <s> writes into OUT/<s>")
      ->capture_default_str();
  app.add_flag("--quick", options.quick,
               "pass --quick to every study (short runs, for smoke tests)");
  app.add_flag("--with-performance", options.with_performance,
               "also run the (long) performance study");
  app.add_option("--studies", options.only, "run only these studies (comma separated)")
      ->delimiter(',')
      ->check(CLI::IsMember(kStudies));
  app.add_option("--jobs", options.jobs,
                 "studies run at once (default: the number of cores; performance always runs "
                 "alone)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--bin-dir", options.bin_dir, "where the study executables are (default: "
                                               "run_all's own directory)");
  app.add_option("--paper-values", options.paper_values_path, "the paper's values (CSV)")
      ->capture_default_str();
  app.footer("Exit status: 0 every study ran, 1 a study is missing or failed (the report is "
             "still written), 2 usage error.");
  try {
    lookahead::ParseRefusingEmptyValues(app, argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& error) {
    std::cerr << "run_all: " << error.what() << " (see --help)\n";
    return 2;
  }
  return std::nullopt;
}

// --bin-dir, else the directory of this executable.
std::filesystem::path StudyDirectory(const RunnerOptions& options, const char* argv0) {
  std::filesystem::path bin = options.bin_dir;
  if (bin.empty()) {
    std::error_code error;
    bin = std::filesystem::read_symlink("/proc/self/exe", error).parent_path();
    if (error) bin = std::filesystem::path(argv0).parent_path();
  }
  return bin;
}

// The studies to run, in kStudies order.
std::vector<std::string> SelectStudies(const RunnerOptions& options) {
  std::vector<std::string> selected;
  for (const std::string& name : kStudies) {
    const bool wanted =
        options.only.empty()
            ? (name != "performance" || options.with_performance)
            : std::find(options.only.begin(), options.only.end(), name) != options.only.end();
    if (wanted) selected.push_back(name);
  }
  return selected;
}

// The job of one study: --out OUT/<name> (and --quick), its stdout staged beside OUT/<name>
// (the study replaces OUT/<name> whole when it finishes).
lookahead::ChildJob StudyJob(const std::string& name, const std::filesystem::path& bin,
                             const std::filesystem::path& out_dir, bool quick) {
  lookahead::ChildJob job{bin / name, {"--out", (out_dir / name).string()},
                          out_dir / ("." + name + ".stdout.tmp")};
  if (quick) job.args.push_back("--quick");
  return job;
}

// Fills `record` from a finished study: its status, stdout moved into its directory, its
// summary and figures. Sets `failed` when it failed.
void FinishStudy(StudyRecord& record, const lookahead::ChildJob& job, int exit_status,
                 double seconds, const std::string& prefix, bool& failed) {
  const std::filesystem::path study_out = job.stdout_path.parent_path() / record.name;
  std::error_code error;
  if (lookahead::ReceivedChildSignal() ||
      std::filesystem::is_directory(study_out / "summary.json", error) ||
      !std::filesystem::exists(study_out / "summary.json", error)) {
    std::filesystem::remove(job.stdout_path, error);
  } else {
    std::filesystem::rename(job.stdout_path, study_out / "stdout.txt", error);
    // Listed beside the study's own files, so that the next run may replace the directory.
    if (!error) {
      try {
        lookahead::ListOutputFile(study_out, "stdout.txt");
      } catch (const std::exception& listing_error) {
        std::cerr << "run_all: " << listing_error.what() << "\n";
      }
    }
  }
  if (const int signal_number = lookahead::ReceivedChildSignal()) {
    std::cerr << "run_all: interrupted by " << (signal_number == SIGINT ? "SIGINT" : "SIGTERM")
              << "; " << record.name << " was stopped (its outputs removed) and waited for\n";
    return;
  }
  record.exit_status = exit_status;
  record.seconds = seconds;
  if (exit_status == 0) {
    record.status = StudyRecord::Status::kDone;
    std::cerr << prefix << " done in " << Seconds(seconds) << " s\n";
  } else {
    record.status = StudyRecord::Status::kFailed;
    failed = true;
    std::cerr << prefix << " FAILED (exit status " << exit_status << ") after "
              << Seconds(seconds) << " s\n";
  }
  record.summary = ReadJson(study_out / "summary.json");
  record.figures = FindFigures(record, study_out);
}

// Runs the studies at `indices` of `records`, at most `jobs` at once; `started` counts the
// studies started so far, for the "[run_all] i/N name ..." progress lines.
void RunStudyGroup(std::vector<StudyRecord>& records, const std::vector<std::size_t>& indices,
                   int jobs, const std::filesystem::path& bin,
                   const std::filesystem::path& out_dir, const RunnerOptions& options,
                   std::size_t total, std::size_t& started, bool& failed) {
  std::vector<lookahead::ChildJob> group;
  std::vector<std::string> prefixes(indices.size());
  for (const std::size_t index : indices) {
    group.push_back(StudyJob(records[index].name, bin, out_dir, options.quick));
  }
  lookahead::RunChildJobs(
      group, jobs,
      [&](std::size_t i) {
        prefixes[i] = "[run_all] " + std::to_string(++started) + "/" + std::to_string(total) +
                      " " + records[indices[i]].name + " ...";
        std::cerr << prefixes[i] << "\n" << std::flush;
      },
      [&](std::size_t i, int exit_status, double seconds) {
        FinishStudy(records[indices[i]], group[i], exit_status, seconds, prefixes[i], failed);
      });
}

// A record for every study of kStudies: run when selected (a missing executable is a failure),
// else skipped with the reason. The selected studies run `--jobs` at a time; performance, whose
// timings need a quiet machine, runs alone after them.
std::vector<StudyRecord> RunStudies(const RunnerOptions& options,
                                    const std::filesystem::path& bin,
                                    const std::filesystem::path& out_dir, bool& failed) {
  const std::vector<std::string> selected = SelectStudies(options);
  std::vector<StudyRecord> records;
  std::vector<std::size_t> parallel, alone;
  for (const std::string& name : kStudies) {
    StudyRecord& record = records.emplace_back();
    record.name = name;
    record.directory = name;
    if (std::find(selected.begin(), selected.end(), name) == selected.end()) {
      record.status = StudyRecord::Status::kSkipped;
      record.skip_reason = name == "performance" && options.only.empty()
                               ? "long: run_all --with-performance"
                               : "not selected by --studies";
    } else if (access((bin / name).c_str(), X_OK) != 0) {
      record.status = StudyRecord::Status::kMissing;
      std::cerr << "[run_all] " << name << " missing (no " << (bin / name).string() << ")\n";
      failed = true;
    } else {
      (name == "performance" ? alone : parallel).push_back(records.size() - 1);
    }
  }
  std::stable_partition(parallel.begin(), parallel.end(), [&](std::size_t index) {
    return std::find(kLongestStudies.begin(), kLongestStudies.end(), records[index].name) !=
           kLongestStudies.end();
  });
  const std::size_t total = parallel.size() + alone.size();
  std::size_t started = 0;
  RunStudyGroup(records, parallel, options.jobs, bin, out_dir, options, total, started, failed);
  RunStudyGroup(records, alone, 1, bin, out_dir, options, total, started, failed);
  return records;
}

}  // namespace

int main(int argc, char** argv) {
  RunnerOptions options;
  if (const std::optional<int> status = ParseArguments(argc, argv, options)) return *status;

  // The paper's values are read first: a file that is missing or does not parse is a usage
  // error before any study runs or anything is written.
  std::vector<lookahead::PaperValue> paper_values;
  try {
    paper_values = lookahead::ReadPaperValues(options.paper_values_path);
  } catch (const std::exception& error) {
    std::cerr << "run_all: --paper-values " << options.paper_values_path << ": " << error.what()
              << "\n";
    return 2;
  }
  lookahead::InstallChildSignalForwarding();
  const std::filesystem::path out_dir(options.out);
  try {
    lookahead::EnsureWritableDirectory(out_dir);
  } catch (const std::exception& error) {
    std::cerr << "run_all: " << error.what() << "\n";
    return 2;
  }
  const std::filesystem::path bin = StudyDirectory(options, argv[0]);

  bool failed = false;

  const std::vector<StudyRecord> records = RunStudies(options, bin, out_dir, failed);
  if (const int signal_number = lookahead::ReceivedChildSignal()) return 128 + signal_number;

  lookahead::ReportContext context;
  context.version = LOOKAHEAD_VERSION;
  context.created_utc = lookahead::CurrentUtcTimestamp();
  for (int i = 0; i < argc; ++i) context.command_line += (i ? " " : "") + std::string(argv[i]);
  context.quick = options.quick;
  try {
    lookahead::WriteFileAtomically(out_dir / "REPORT.md",
                                   lookahead::BuildReport(records, paper_values, context));
  } catch (const std::exception& error) {
    std::cerr << "run_all: " << error.what() << "\n";
    return 1;
  }
  for (const std::string& row : lookahead::UnmatchedPaperRows(records, paper_values)) {
    std::cerr << "run_all: a paper value matches nothing: " << row << "\n";
    failed = true;
  }
  std::cerr << "[run_all] report: " << (out_dir / "REPORT.md").string()
            << (failed ? " (some studies missing or failed)" : "") << "\n";
  return failed ? 1 : 0;
}
