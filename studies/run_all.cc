// The driver: runs every study with the paper's settings and writes the reproduction report.
//
// Runs, as child processes found next to this executable, position_ramp, position_sine,
// pendulum_constant, pendulum_sine, platoon, memoryless, stability_boundary,
// integrator_comparison, variants (and performance with --with-performance: it is long), each with
// --out OUT/<study> (plus --quick when given), its stdout saved to OUT/<study>/stdout.txt and
// its stderr (progress) passed through. Progress on stderr: "[run_all] 3/8 pendulum_constant
// ... done in 2.1 s". Then writes OUT/REPORT.md: every study's figures, its cases, and the
// paper's values (data/paper_values.csv) beside ours with a generated comparison and a note.
// Run:    run_all [--out DIR] [--quick] [--with-performance] [--studies a,b] [--bin-dir DIR]
//         [--paper-values FILE]
// Exit:   0 all studies ran; 1 a study is missing from the build directory or failed (the
//         report is still written for the others); 2 usage error.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/paper_report.h"
#include "lookahead/io/atomic_file.h"
#include "lookahead/io/json_summary.h"
#include "lookahead/version.h"

extern char** environ;

namespace {

using lookahead::StudyRecord;

const std::vector<std::string> kStudies{"position_ramp",      "position_sine",
                                        "pendulum_constant",  "pendulum_sine",
                                        "platoon",            "memoryless",
                                        "stability_boundary", "integrator_comparison",
                                        "variants",           "performance"};

// SIGINT / SIGTERM: forwarded to the running study, which removes its staged outputs and
// exits; run_all waits for it and then stops with 128 + signal.
volatile sig_atomic_t g_child = 0;
volatile sig_atomic_t g_signal = 0;

void OnSignal(int signal_number) {
  g_signal = signal_number;
  if (g_child > 0) kill(static_cast<pid_t>(g_child), signal_number);
}

void InstallSignalForwarding() {
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR and loops
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// Runs `program args...` with stdout to `stdout_path`; returns the exit status (128 + signal
// when killed, -1 when it could not be started). A signal to run_all meanwhile is forwarded
// to the child, and the child is waited for.
int RunChild(const std::filesystem::path& program, const std::vector<std::string>& args,
             const std::filesystem::path& stdout_path) {
  std::vector<std::string> storage{program.string()};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : storage) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return -1;
  g_child = pid;
  if (g_signal) kill(pid, g_signal);  // arrived between the spawn and g_child
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      g_child = 0;
      return -1;
    }
  }
  g_child = 0;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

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
  app.add_option("--bin-dir", options.bin_dir, "where the study executables are (default: "
                                               "run_all's own directory)");
  app.add_option("--paper-values", options.paper_values_path, "the paper's values (CSV)")
      ->capture_default_str();
  app.footer("Exit status: 0 every study ran, 1 a study is missing or failed (the report is "
             "still written), 2 usage error.");
  try {
    app.parse(argc, argv);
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

// Runs one study with --out OUT/<name> (and --quick), its stdout to OUT/<name>/stdout.txt;
// `prefix` starts its progress lines. Sets `failed` when it is missing or fails.
StudyRecord RunOneStudy(const std::string& name, const std::string& prefix,
                        const std::filesystem::path& bin, const std::filesystem::path& out_dir,
                        bool quick, bool& failed) {
  StudyRecord record;
  record.name = name;
  record.directory = name;
  const std::filesystem::path program = bin / name;
  if (access(program.c_str(), X_OK) != 0) {
    record.status = StudyRecord::Status::kMissing;
    std::cerr << prefix << " missing (no " << program.string() << ")\n";
    failed = true;
    return record;
  }
  std::cerr << prefix << "\n" << std::flush;
  const std::filesystem::path study_out = out_dir / name;
  // The study replaces study_out whole when it finishes; its stdout waits beside it.
  const std::filesystem::path stdout_staging = out_dir / ("." + name + ".stdout.tmp");
  std::vector<std::string> args{"--out", study_out.string()};
  if (quick) args.push_back("--quick");
  const auto start = std::chrono::steady_clock::now();
  record.exit_status = RunChild(program, args, stdout_staging);
  std::error_code error;
  if (g_signal || std::filesystem::is_directory(study_out / "summary.json", error) ||
      !std::filesystem::exists(study_out / "summary.json", error)) {
    std::filesystem::remove(stdout_staging, error);
  } else {
    std::filesystem::rename(stdout_staging, study_out / "stdout.txt", error);
  }
  if (g_signal) {
    std::cerr << "run_all: interrupted by " << (g_signal == SIGINT ? "SIGINT" : "SIGTERM")
              << "; " << name << " was stopped (its outputs removed) and waited for\n";
    return record;
  }
  record.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (record.exit_status == 0) {
    record.status = StudyRecord::Status::kDone;
    std::cerr << prefix << " done in " << Seconds(record.seconds) << " s\n";
  } else {
    record.status = StudyRecord::Status::kFailed;
    failed = true;
    std::cerr << prefix << " FAILED (exit status " << record.exit_status << ") after "
              << Seconds(record.seconds) << " s\n";
  }
  record.summary = ReadJson(study_out / "summary.json");
  record.figures = FindFigures(record, study_out);
  return record;
}

// A record for every study of kStudies: run when selected, else skipped with the reason.
std::vector<StudyRecord> RunStudies(const RunnerOptions& options,
                                    const std::filesystem::path& bin,
                                    const std::filesystem::path& out_dir, bool& failed) {
  const std::vector<std::string> selected = SelectStudies(options);
  std::vector<StudyRecord> records;
  const std::size_t total = selected.size();
  std::size_t started = 0;
  for (const std::string& name : kStudies) {
    if (std::find(selected.begin(), selected.end(), name) == selected.end()) {
      StudyRecord record;
      record.name = name;
      record.directory = name;
      record.status = StudyRecord::Status::kSkipped;
      record.skip_reason = name == "performance" && options.only.empty()
                               ? "long: run_all --with-performance"
                               : "not selected by --studies";
      records.push_back(record);
      continue;
    }
    const std::size_t index = ++started;
    const std::string prefix = "[run_all] " + std::to_string(index) + "/" +
                               std::to_string(total) + " " + name + " ...";
    if (g_signal) break;
    records.push_back(RunOneStudy(name, prefix, bin, out_dir, options.quick, failed));
    if (g_signal) break;
  }
  return records;
}

}  // namespace

int main(int argc, char** argv) {
  RunnerOptions options;
  if (const std::optional<int> status = ParseArguments(argc, argv, options)) return *status;

  InstallSignalForwarding();
  const std::filesystem::path out_dir(options.out);
  try {
    lookahead::EnsureWritableDirectory(out_dir);
  } catch (const std::exception& error) {
    std::cerr << "run_all: " << error.what() << "\n";
    return 2;
  }
  const std::filesystem::path bin = StudyDirectory(options, argv[0]);

  bool failed = false;
  std::vector<lookahead::PaperValue> paper_values;
  try {
    paper_values = lookahead::ReadPaperValues(options.paper_values_path);
  } catch (const std::exception& error) {
    std::cerr << "run_all: paper values: " << error.what() << "\n";
    failed = true;
  }

  const std::vector<StudyRecord> records = RunStudies(options, bin, out_dir, failed);
  if (g_signal) return 128 + g_signal;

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
