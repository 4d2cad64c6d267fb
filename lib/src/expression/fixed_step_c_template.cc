#include "fixed_step_c_template.h"

#include <regex>

namespace lookahead::expression_internal {

const char* const kFixedStepCSlope = R"(
/* K = df/dx W + [0 | df/du] (the variational equation's slope). */
static void $P_slope($R* K, const $R* dfdx, const $R* W, const $R* dfdu) {
  int r, j, l;
  for (j = 0; j < $P_M; ++j) {
    for (r = 0; r < $P_N; ++r) {
      $R sum = dfdx[r * $P_N] * W[j];
      for (l = 1; l < $P_N; ++l) sum += dfdx[r * $P_N + l] * W[l * $P_M + j];
      if (j >= $P_M - $P_K) sum += dfdu[r * $P_K + (j - ($P_M - $P_K))];
      K[r * $P_M + j] = sum;
    }
  }
}
)";

const char* const kFixedStepCRk4Helpers = R"(
static void $P_set_sum_scaled($R* y, const $R* x, $R a, const $R* z, int size) {
  int i;
  for (i = 0; i < size; ++i) y[i] = x[i] + a * z[i];
}

static void $P_add_rk4($R* y, $R a, const $R* z1, const $R* z2, const $R* z3, const $R* z4,
                       int size) {
  int i;
  for (i = 0; i < size; ++i) y[i] += a * (z1[i] + LIT(2.0) * z2[i] + LIT(2.0) * z3[i] + z4[i]);
}
)";

const char* const kFixedStepCEulerStep = R"(    $P_plant_f_and_jacobians(t, ws->xi, u, ws->k1, ws->dfdx, ws->dfdu);
    $P_slope(ws->K1, ws->dfdx, ws->W, ws->dfdu);
    for (a = 0; a < $P_N; ++a) ws->xi[a] += h * ws->k1[a];
    for (a = 0; a < $P_N * $P_M; ++a) ws->W[a] += h * ws->K1[a];
)";

const char* const kFixedStepCRk4Step = R"(    const $R half = LIT(0.5) * h;
    $P_plant_f_and_jacobians(t, ws->xi, u, ws->k1, ws->dfdx, ws->dfdu);
    $P_slope(ws->K1, ws->dfdx, ws->W, ws->dfdu);
    $P_set_sum_scaled(ws->stage, ws->xi, half, ws->k1, $P_N);
    $P_set_sum_scaled(ws->stage_W, ws->W, half, ws->K1, $P_N * $P_M);
    $P_plant_f_and_jacobians(t + half, ws->stage, u, ws->k2, ws->dfdx, ws->dfdu);
    $P_slope(ws->K2, ws->dfdx, ws->stage_W, ws->dfdu);
    $P_set_sum_scaled(ws->stage, ws->xi, half, ws->k2, $P_N);
    $P_set_sum_scaled(ws->stage_W, ws->W, half, ws->K2, $P_N * $P_M);
    $P_plant_f_and_jacobians(t + half, ws->stage, u, ws->k3, ws->dfdx, ws->dfdu);
    $P_slope(ws->K3, ws->dfdx, ws->stage_W, ws->dfdu);
    $P_set_sum_scaled(ws->stage, ws->xi, h, ws->k3, $P_N);
    $P_set_sum_scaled(ws->stage_W, ws->W, h, ws->K3, $P_N * $P_M);
    $P_plant_f_and_jacobians(t + h, ws->stage, u, ws->k4, ws->dfdx, ws->dfdu);
    $P_slope(ws->K4, ws->dfdx, ws->stage_W, ws->dfdu);
    $P_add_rk4(ws->xi, h / LIT(6.0), ws->k1, ws->k2, ws->k3, ws->k4, $P_N);
    $P_add_rk4(ws->W, h / LIT(6.0), ws->K1, ws->K2, ws->K3, ws->K4, $P_N * $P_M);
)";

std::string FixedStepCLoop(const std::string& step_body) {
  return "  memcpy(ws->xi, x, sizeof ws->xi);\n"
         "  memset(ws->W, 0, sizeof ws->W);\n"
         "  for (a = 0; a < $P_M - $P_K; ++a) ws->W[a * $P_M + a] = LIT(1.0);\n"
         "  for (i = 0; i < $STEPS; ++i) {\n"
         "    const $R t = t0 + ($R)i * step;\n"
         "    const $R h = (i + 1 >= $STEPS ? t1 : t0 + ($R)(i + 1) * step) - t;\n" +
         step_body + "  }\n";
}

namespace {

std::string ReplaceToken(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// The storage of one run with M columns, the two loops and PREFIX_run_SUFFIX.
std::string KernelVariant(const std::string& name, const std::string& plant_prefix, int n, int k,
                          bool with_dx_dx0) {
  const int m = with_dx_dx0 ? n + k : k;
  std::string text =
      "\n#define $P_N " + std::to_string(n) + "\n#define $P_K " + std::to_string(k) +
      "\n#define $P_M " + std::to_string(m) + "\n#define $P_plant_f_and_jacobians " +
      plant_prefix + "_f_and_jacobians\n"
      "typedef struct {\n"
      "  $R xi[$P_N], stage[$P_N], k1[$P_N], k2[$P_N], k3[$P_N], k4[$P_N];\n"
      "  $R W[$P_N * $P_M], stage_W[$P_N * $P_M];\n"
      "  $R K1[$P_N * $P_M], K2[$P_N * $P_M], K3[$P_N * $P_M], K4[$P_N * $P_M];\n"
      "  $R dfdx[$P_N * $P_N], dfdu[$P_N * $P_K];\n"
      "} $P_workspace;\n" +
      std::string(kFixedStepCSlope) + kFixedStepCRk4Helpers +
      "\nstatic void $P_euler($P_workspace* ws, long steps, $R t0, $R t1, $R step, const $R* x,\n"
      "                       const $R* u) {\n  long i;\n  int a;\n" +
      FixedStepCLoop(kFixedStepCEulerStep) +
      "}\n\nstatic void $P_rk4($P_workspace* ws, long steps, $R t0, $R t1, $R step, const $R* x,\n"
      "                     const $R* u) {\n  long i;\n  int a;\n" +
      FixedStepCLoop(kFixedStepCRk4Step) + "}\n\nvoid $P(int rk4, long steps, $R t0, $R t1, $R step, const $R* u, $R* x, " +
      (with_dx_dx0 ? "$R* dx_dx0, long ld_x0, " : "") +
      "$R* dx_du, long ld_du) {\n"
      "  $P_workspace storage;\n  $P_workspace* ws = &storage;\n  int r, c;\n"
      "  if (rk4) {\n    $P_rk4(ws, steps, t0, t1, step, x, u);\n  } else {\n"
      "    $P_euler(ws, steps, t0, t1, step, x, u);\n  }\n"
      "  memcpy(x, ws->xi, sizeof ws->xi);\n"
      "  for (c = 0; c < $P_K; ++c) {\n"
      "    for (r = 0; r < $P_N; ++r) dx_du[c * ld_du + r] = ws->W[r * $P_M + ($P_M - $P_K) + c];\n"
      "  }\n" +
      (with_dx_dx0 ? "  for (c = 0; c < $P_N; ++c) {\n"
                     "    for (r = 0; r < $P_N; ++r) dx_dx0[c * ld_x0 + r] = ws->W[r * $P_M + c];\n"
                     "  }\n"
                   : "") +
      "}\n";
  text = ReplaceToken(text, "$STEPS", "steps");
  text = ReplaceToken(text, "$P", name);
  text = ReplaceToken(text, "$R", "double");
  static const std::regex literal(R"(LIT\(([^)]*)\))");
  return std::regex_replace(text, literal, "$1");
}

}  // namespace

std::string FixedStepKernelC(const std::string& prefix, const std::string& plant_prefix, int n,
                             int k) {
  return "\n#include <string.h>\n" +
         KernelVariant(prefix + "_run_u", plant_prefix, n, k, false) +
         KernelVariant(prefix + "_run_xu", plant_prefix, n, k, true);
}

}  // namespace lookahead::expression_internal
