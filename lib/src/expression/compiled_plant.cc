#include "compiled_plant.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include "expression_names.h"
#include "fixed_step_c_template.h"
#include "tape_c_source.h"

extern char** environ;

namespace lookahead::expression_internal {
namespace {

constexpr const char* kCompiledContext = "expression plant";
constexpr const char* kCompiledPrefix = "lookahead_plant";
constexpr const char* kKernelPlantPrefix = "lookahead_kernel_plant";
// Position-independent, IEEE arithmetic as the tape does it: no contraction into fused
// multiply-adds, no fast-math reordering, so the compiled functions equal the tape's.
const std::vector<std::string> kCompiledFlags = {"-std=c99", "-O3", "-fno-plt", "-fPIC", "-shared",
                                                 "-ffp-contract=off"};

std::string ReplaceEvery(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

[[noreturn]] void Fail(const std::string& problem) {
  ThrowExpressionError(kCompiledContext, "evaluator", -1, "", "compiled: " + problem,
                       "compiled");
}

// The compiler and where it came from, for messages.
struct CCompiler {
  std::string command;
  std::string origin;  // "LOOKAHEAD_CC='gcc'" or "the C compiler found at configure time"
};

// $LOOKAHEAD_CC, else the one found at configure time.
CCompiler Compiler() {
  const char* environment = std::getenv("LOOKAHEAD_CC");
  if (environment != nullptr && *environment != '\0') {
    return {environment, std::string("LOOKAHEAD_CC='") + environment + "'"};
  }
  const std::string configured = LOOKAHEAD_DEFAULT_C_COMPILER;
  if (configured.empty()) {
    Fail("no C compiler: CMake found none at configure time and LOOKAHEAD_CC is not set "
         "(set it to a C compiler, or use the evaluator tape)");
  }
  return {configured, "the C compiler found at configure time ('" + configured + "')"};
}

// $XDG_CACHE_HOME/lookahead, else $HOME/.cache/lookahead.
std::filesystem::path CacheDirectory() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg != nullptr && *xdg != '\0') return std::filesystem::path(xdg) / "lookahead";
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0') {
    Fail("no cache directory: neither XDG_CACHE_HOME nor HOME is set");
  }
  return std::filesystem::path(home) / ".cache" / "lookahead";
}

// 64-bit FNV-1a of text, 16 hexadecimal digits.
std::string Hash(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  char digits[17];
  std::snprintf(digits, sizeof digits, "%016llx", static_cast<unsigned long long>(hash));
  return digits;
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A name no other thread or process uses at the same time.
std::string UniqueSuffix() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
}

// Runs compiler flags... -o object source -lm, its output into log; the exit status, or
// throws when it cannot be started.
int RunCompiler(const CCompiler& compiler, const std::filesystem::path& source,
                const std::filesystem::path& object, const std::filesystem::path& log) {
  std::vector<std::string> words = {compiler.command};
  words.insert(words.end(), kCompiledFlags.begin(), kCompiledFlags.end());
  for (const std::string& word : {std::string("-o"), object.string(), source.string(),
                                 std::string("-lm")}) {
    words.push_back(word);
  }
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, compiler.command.c_str(), &actions, nullptr,
                                   argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    Fail(compiler.origin + " cannot be run: " + std::strerror(spawned));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// Compiles source into object (under a temporary name, then renamed into place).
void Compile(const CCompiler& compiler, const std::string& source,
             const std::filesystem::path& object) {
  const std::filesystem::path directory = object.parent_path();
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    Fail("the cache directory " + directory.string() + " cannot be made: " + error.message() +
         " (set XDG_CACHE_HOME to a writable directory, or use the evaluator tape)");
  }
  const std::string temporary = object.string() + ".tmp-" + UniqueSuffix();
  const std::filesystem::path c_file = temporary + ".c";
  const std::filesystem::path log = temporary + ".log";
  {
    std::ofstream out(c_file);
    out << source;
    out.close();
    if (!out) {
      Fail("the cache directory " + directory.string() + " is not writable (" +
           c_file.string() + ": " + std::strerror(errno) +
           "; set XDG_CACHE_HOME to a writable directory, or use the evaluator tape)");
    }
  }
  int status = 0;
  try {
    status = RunCompiler(compiler, c_file, temporary, log);
  } catch (...) {
    std::filesystem::remove(c_file, error);
    std::filesystem::remove(log, error);
    throw;
  }
  const std::string output = ReadText(log);
  std::filesystem::remove(c_file, error);
  std::filesystem::remove(log, error);
  if (status != 0) {
    std::filesystem::remove(temporary, error);
    Fail(compiler.origin + " failed (exit status " + std::to_string(status) +
         ") on the plant's C: " + output);
  }
  std::filesystem::rename(temporary, object, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    Fail("cannot move the compiled plant into the cache as " + object.string() + ": " +
         error.message());
  }
}

template <class Function>
void Resolve(void* handle, const std::string& path, const char* suffix, Function& function) {
  const std::string name = std::string(kCompiledPrefix) + suffix;
  void* symbol = ::dlsym(handle, name.c_str());
  if (symbol == nullptr) Fail("the cached object " + path + " has no function " + name);
  function = reinterpret_cast<Function>(symbol);
}

}  // namespace

std::string CompileToCache(const std::string& source, const std::string& stem) {
  const CCompiler compiler = Compiler();
  std::string identity = source + '\n' + compiler.command;
  for (const std::string& flag : kCompiledFlags) identity += ' ' + flag;
  const std::filesystem::path object = CacheDirectory() / (stem + "-" + Hash(identity) + ".so");
  std::error_code error;
  if (!std::filesystem::exists(object, error)) Compile(compiler, source, object);
  return object.string();
}

std::shared_ptr<const CompiledPlantLibrary> CompiledPlantLibrary::Load(const Tape& tape, int n,
                                                                        int k, int p) {
  TapeCOptions options;
  options.prefix = kCompiledPrefix;
  options.n = n;
  options.k = k;
  options.p = p;
  const TapeCSource c = EmitTapeC(tape, options);
  // The kernels call a row-major copy of f and its Jacobians, static so that the compiler
  // inlines it into their loops.
  options.prefix = kKernelPlantPrefix;
  options.row_major = true;
  const std::string kernel_plant =
      ReplaceEvery(EmitTapeC(tape, options).definitions, std::string("void ") + kKernelPlantPrefix,
              std::string("static void ") + kKernelPlantPrefix);
  const std::string source = c.declarations + c.definitions + kernel_plant +
                             FixedStepKernelC(kCompiledPrefix, kKernelPlantPrefix, n, k);
  std::shared_ptr<CompiledPlantLibrary> library(new CompiledPlantLibrary());
  library->path_ = CompileToCache(source, "plant");
  library->handle_ = ::dlopen(library->path_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library->handle_ == nullptr) {
    Fail("dlopen refused " + library->path_ + ": " + ::dlerror());
  }
  CompiledPlantFunctions& functions = library->functions_;
  Resolve(library->handle_, library->path_, "_f", functions.f);
  Resolve(library->handle_, library->path_, "_f_and_jacobians", functions.f_and_jacobians);
  Resolve(library->handle_, library->path_, "_jacobians", functions.jacobians);
  Resolve(library->handle_, library->path_, "_h", functions.h);
  Resolve(library->handle_, library->path_, "_dhdx", functions.dhdx);
  Resolve(library->handle_, library->path_, "_run_u", functions.run_u);
  Resolve(library->handle_, library->path_, "_run_xu", functions.run_xu);
  return library;
}

CompiledPlantLibrary::~CompiledPlantLibrary() {
  if (handle_ != nullptr) ::dlclose(handle_);
}

}  // namespace lookahead::expression_internal
