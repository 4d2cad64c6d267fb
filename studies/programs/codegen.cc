// codegen CASE.toml --out DIR [--prefix NAME] [--precision double|float]: the case's
// sampled-data controller as C99 source.
//
// Generates from a case file (the shared flags override it) the controller NAME.h / NAME.c
// (GenerateController, lookahead/codegen/controller_c_source.h), the demo NAME_demo.c of the
// case's closed loop and a CMakeLists.txt that builds both with a C compiler and libm. A case
// the generator does not implement (adaptive or CVODES lookahead, finite-difference or
// analytic derivatives, a memoryless or built-in plant, ...) is refused with exit 2 naming the
// key, before anything is written.
// Run:    codegen CASE.toml [--out DIR] [--prefix NAME] [--precision double|float]
//         [the shared flags of track]
// Writes: DIR/NAME.h, DIR/NAME.c, DIR/NAME_demo.c, DIR/CMakeLists.txt, DIR/summary.json (the
//         case file, the overrides, the files written, the sample period and its source).
#include <cstdio>
#include <regex>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "common/case_program.h"
#include "common/study_options.h"
#include "lookahead/codegen/controller_c_source.h"
#include "lookahead/io/json_summary.h"

int main(int argc, char** argv) {
  using namespace lookahead;
  CaseProgram program({{"--quick", "codegen writes source, it runs nothing"},
                       {"--seed", "nothing in codegen is random"}});
  std::string prefix = "controller";
  std::string precision = "double";
  ControllerCodeOptions code_options;
  StudyDescription description = program.Description(
      "codegen",
      "codegen CASE.toml: the case's sampled-data Newton-flow controller as C99 source "
      "(NAME.h, NAME.c: no allocation, a caller-owned workspace), a demo of its closed loop "
      "(NAME_demo.c) and a CMakeLists.txt that builds both with a C compiler and libm.",
      [&](const StudyOptions& options) {
        program.Load(options);
        code_options.prefix = prefix;
        if (precision != "double" && precision != "float") {
          throw std::invalid_argument("--precision: \"" + precision +
                                      "\"; must be one of double, float");
        }
        code_options.precision = ParseCScalarType(precision);
        if (!std::regex_match(prefix, std::regex("[A-Za-z_][A-Za-z0-9_]{0,57}"))) {
          throw std::invalid_argument("--prefix: \"" + prefix +
                                      "\"; must be a C identifier of at most 58 characters");
        }
        try {
          CheckControllerGeneratable(program.file().closed_loop);
          GenerateController(program.file().closed_loop, code_options);
        } catch (const CodegenUnsupported& error) {
          program.file().Fail(error.key(), error.what() + error.key().size() + 2);
        }
      });
  const auto case_argument = description.add_flags;
  description.add_flags = [&, case_argument](CLI::App& app) {
    if (case_argument) case_argument(app);
    app.add_option("--prefix", prefix, "the C prefix of every name and file (default controller)");
    app.add_option("--precision", precision, "double (default) or float arithmetic");
  };
  return RunStudy(argc, argv, description, [&](const StudyOptions& options) {
    const GeneratedController controller =
        GenerateController(program.file().closed_loop, code_options);
    const auto paths = WriteGeneratedController(controller, options.out);
    JsonSummary summary(options.study, options.command_line);
    program.Describe(summary, options);
    nlohmann::json files = nlohmann::json::array();
    for (const auto& path : paths) files.push_back(path.filename().string());
    summary.root()["generated"] = {{"prefix", code_options.prefix},
                                   {"precision", CScalarTypeName(code_options.precision)},
                                   {"sample_period", controller.sample_period},
                                   {"sample_period_source", controller.sample_period_source},
                                   {"files", files}};
    summary.Write(options.out / "summary.json");
    std::printf("codegen: %s -> %s (%s, h = %g s)\n", program.file().closed_loop.label.c_str(),
                options.out_requested.string().c_str(), CScalarTypeName(code_options.precision).c_str(),
                controller.sample_period);
    return 0;
  });
}
