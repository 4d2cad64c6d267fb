#pragma once
// Private: the one place that knows which SUNDIALS version the library is built against.
// Written and tested against SUNDIALS 6.4 (the CMake minimum is 6). The 7.x branches follow the
// 7.0 release notes (realtype removed, SUNContext_Create takes a SUNComm, per-package error
// handlers replaced by the context's handler stack) and are not compiled in this build.

#include <cvodes/cvodes.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>
#include <sundials/sundials_version.h>

#include <string>
#include <type_traits>

namespace lookahead::sundials_compat {

#if SUNDIALS_VERSION_MAJOR >= 7
using Real = sunrealtype;
using Boolean = sunbooleantype;
#else
using Real = realtype;
using Boolean = booleantype;
#endif

static_assert(std::is_same_v<Real, double>,
              "lookahead maps SUNDIALS vectors onto Eigen double vectors: build SUNDIALS with "
              "double precision");

// SUNContext_Create without a communicator; returns 0 on success.
inline int CreateContext(SUNContext* context) {
#if SUNDIALS_VERSION_MAJOR >= 7
  return SUNContext_Create(SUN_COMM_NULL, context);
#else
  return SUNContext_Create(nullptr, context);
#endif
}

// Silences SUNDIALS' printing for this solver and routes the message of every error (not of
// warnings) into *sink, which must outlive the solver. Never throws: the handler runs inside C
// frames. Returns a CV_* flag.
#if SUNDIALS_VERSION_MAJOR >= 7
inline void StoreErrorMessage(int /*line*/, const char* function, const char* /*file*/,
                              const char* message, SUNErrCode /*code*/, void* sink_pointer,
                              SUNContext /*context*/) {
  try {
    auto* sink = static_cast<std::string*>(sink_pointer);
    *sink = std::string(function ? function : "?") + ": " + (message ? message : "");
  } catch (...) {
    // Out of memory while storing a message: keep the previous one.
  }
}

inline int InstallErrorHandler(void* /*cvode_memory*/, SUNContext context, std::string* sink) {
  if (SUNContext_ClearErrHandlers(context) != 0) return CV_ILL_INPUT;
  return SUNContext_PushErrHandler(context, StoreErrorMessage, sink) == 0 ? CV_SUCCESS
                                                                          : CV_ILL_INPUT;
}
#else
inline void StoreErrorMessage(int error_code, const char* module, const char* function,
                              char* message, void* sink_pointer) {
  if (error_code >= 0) return;  // warnings (CV_WARNING) are not failures
  try {
    auto* sink = static_cast<std::string*>(sink_pointer);
    *sink = std::string(module ? module : "?") + " " + (function ? function : "?") + ": " +
            (message ? message : "");
  } catch (...) {
    // Out of memory while storing a message: keep the previous one.
  }
}

inline int InstallErrorHandler(void* cvode_memory, SUNContext /*context*/, std::string* sink) {
  return CVodeSetErrHandlerFn(cvode_memory, StoreErrorMessage, sink);
}
#endif

}  // namespace lookahead::sundials_compat
