#include "lookahead/codegen/loaded_controller.h"

#include <dlfcn.h>

#include <stdexcept>

#include "../expression/compiled_plant.h"

namespace lookahead {
namespace {

const std::string& FileText(const GeneratedController& controller, const std::string& name) {
  for (const GeneratedFile& file : controller.files) {
    if (file.name == name) return file.text;
  }
  throw std::invalid_argument("LoadedController: the generated controller has no file " + name);
}

// One translation unit: NAME.c with NAME.h in place of its #include, and the shim.
std::string LoadableSource(const GeneratedController& controller, const std::string& prefix) {
  std::string source = FileText(controller, prefix + ".c");
  const std::string include = "#include \"" + prefix + ".h\"";
  const std::size_t at = source.find(include);
  if (at == std::string::npos) {
    throw std::invalid_argument("LoadedController: " + prefix + ".c does not include " + prefix +
                                ".h");
  }
  source.replace(at, include.size(), FileText(controller, prefix + ".h"));
  const std::string ws = prefix + "_workspace";
  // The controller's own functions hidden, so that in the position-independent object the
  // compiler may inline them into each other as in a static build (an exported function is
  // interposable, and calls to it stay calls); only the shim is exported.
  return "#include <math.h>\n#include <string.h>\n#pragma GCC visibility push(hidden)\n" + source +
         "\n#pragma GCC visibility pop\nunsigned long lookahead_loaded_workspace_size(void) { return sizeof(" + ws +
         "); }\nvoid lookahead_loaded_init(void* ws, const double* u0) { " + prefix + "_init((" +
         ws + "*)ws, u0); }\nint lookahead_loaded_step_until(void* ws, double t, double t_next, "
         "const double* x, double* u) {\n  return " + prefix + "_step_until((" + ws +
         "*)ws, t, t_next, x, u);\n}\n";
}

void* Symbol(void* handle, const std::string& path, const char* name) {
  void* symbol = ::dlsym(handle, name);
  if (symbol == nullptr) {
    throw std::runtime_error("LoadedController: " + path + " has no function " + name);
  }
  return symbol;
}

}  // namespace

std::shared_ptr<const LoadedController> LoadedController::Load(
    const GeneratedController& controller, const std::string& prefix) {
  const std::string source = LoadableSource(controller, prefix);
  std::shared_ptr<LoadedController> loaded(new LoadedController());
  loaded->path_ = expression_internal::CompileToCache(source, "controller");
  loaded->handle_ = ::dlopen(loaded->path_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (loaded->handle_ == nullptr) {
    throw std::runtime_error("LoadedController: dlopen refused " + loaded->path_ + ": " +
                             ::dlerror());
  }
  void* handle = loaded->handle_;
  const auto size = reinterpret_cast<unsigned long (*)()>(
      Symbol(handle, loaded->path_, "lookahead_loaded_workspace_size"));
  loaded->workspace_size_ = size();
  loaded->init_ = reinterpret_cast<void (*)(void*, const double*)>(
      Symbol(handle, loaded->path_, "lookahead_loaded_init"));
  loaded->step_until_ = reinterpret_cast<int (*)(void*, double, double, const double*, double*)>(
      Symbol(handle, loaded->path_, "lookahead_loaded_step_until"));
  return loaded;
}

LoadedController::~LoadedController() {
  if (handle_ != nullptr) ::dlclose(handle_);
}

}  // namespace lookahead
