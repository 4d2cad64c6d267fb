// The generated demo (the case's closed loop) and CMakeLists.txt.
#include "codegen_parts.h"
#include "c_literal.h"

namespace lookahead::codegen_internal {
namespace {

const char* kDemo = R"(/* $P_demo.c: the closed loop of the case "$LABEL": the plant integrated by the loop
 * integrator ($LOOP, $LOOP_STEPS step(s) per sample period) with the input held, the controller
 * every sample period h = $P_SAMPLE_PERIOD s over [0, $T_FINAL]. Prints every recorded sample as
 *   sample t x_1 .. x_n u_1 .. u_k
 * (u: the input held from t on), then the metrics of track's summary.json ("metric NAME
 * value..."): error_integral, mean_abs_error and max_abs_error over the error window,
 * max_abs_output, final_output, final_state, peak_abs_input, peak_abs_input_rate,
 * input_limit_violation, min_reciprocal_condition, status, diverged, divergence_time. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "$P.h"

#define SAMPLES $SAMPLES
#define STRIDE $STRIDE

/* The plant over [t0, t1] with u held: m steps of the loop integrator. */
static void advance($R t0, $R t1, long m, $R* x, const $R* u) {
  $R k1[$P_N], k2[$P_N], k3[$P_N], k4[$P_N], stage[$P_N];
  const $R step = (t1 - t0) / ($R)m;
  long i;
  int a;
  for (i = 0; i < m; ++i) {
    const $R t = t0 + ($R)i * step;
    const $R h = (i + 1 >= m ? t1 : t0 + ($R)(i + 1) * step) - t;
$LOOP_BODY  }
  (void)k2; (void)k3; (void)k4; (void)stage;
}

int main(void) {
  static $P_workspace ws;
  $R x[$P_N] = {$X0};
  const $R u0[$P_K] = {$U0};
  const $R window[2] = {$WINDOW};
$BOX  $R u[$P_K], y[$P_K], r[$P_K], final_x[$P_N], final_y[$P_K];
  $R previous_t = 0, previous_e = 0, integral = 0, max_error = NAN, peak_u = 0, peak_rate = 0;
  $R max_output = 0, violation = 0, min_rcond = NAN;
  int has_previous = 0, diverged = 0, a;
  const char* status_name = "completed";
  memset(final_x, 0, sizeof final_x);
  memset(final_y, 0, sizeof final_y);
  long j;
  double divergence_time = NAN;
  $P_init(&ws, u0);
  for (j = 0;; ++j) {
    const $R t = j >= SAMPLES ? $T_FINAL : ($R)j * $P_SAMPLE_PERIOD;
    const $R t_next = j + 1 >= SAMPLES ? $T_FINAL : ($R)(j + 1) * $P_SAMPLE_PERIOD;
    const int record = j % STRIDE == 0 || j == SAMPLES;
    int status;
    if (record) {
      $R e = 0;
      printf("sample %.17g", (double)t);
      for (a = 0; a < $P_N; ++a) printf(" %.17g", (double)x[a]);
      for (a = 0; a < $P_K; ++a) printf(" %.17g", (double)ws.u[a]);
      printf("\n");
      $P_plant_output(x, y);
      $P_reference(t, r, NULL);
      memcpy(final_x, x, sizeof final_x);
      memcpy(final_y, y, sizeof final_y);
      for (a = 0; a < $P_K; ++a) {
        e += (r[a] - y[a]) * (r[a] - y[a]);
        if (FABS(ws.u[a]) > peak_u) peak_u = FABS(ws.u[a]);
        if (FABS(y[a]) > max_output) max_output = FABS(y[a]);
      }
      e = SQRT(e);
      if (t >= window[0] && t <= window[1] && (isnan(max_error) || e > max_error)) max_error = e;
$VIOLATION
      if (has_previous) { /* the trapezoid rule over the window, e linear between samples */
        const $R left = previous_t > window[0] ? previous_t : window[0];
        const $R right = t < window[1] ? t : window[1];
        if (right > left) {
          const $R width = t - previous_t;
          const $R e_left = previous_e + (e - previous_e) * ((left - previous_t) / width);
          const $R e_right = previous_e + (e - previous_e) * ((right - previous_t) / width);
          integral += LIT(0.5) * (right - left) * (e_left + e_right);
        }
      }
      previous_t = t;
      previous_e = e;
      has_previous = 1;
    }
    status = $P_step_until(&ws, t, j >= SAMPLES ? t : t_next, x, u);
    if (status == $P_SINGULAR || status == $P_NON_FINITE) {
      diverged = 1;
      divergence_time = (double)t;
      status_name = status == $P_SINGULAR ? "singular_jacobian" : "diverged";
      printf("stopped %.17g %s (rcond %.3g)\n", (double)t,
             status == $P_SINGULAR ? "singular dg/du" : "non-finite rate", (double)ws.rcond);
      break;
    }
    if (record) {
      for (a = 0; a < $P_K; ++a) {
        if (FABS(ws.rate[a]) > peak_rate) peak_rate = FABS(ws.rate[a]);
      }
      if (!isnan(ws.rcond) && !(min_rcond <= ws.rcond)) min_rcond = ws.rcond;
    }
    if (j >= SAMPLES) break;
    advance(t, t_next, j + 1 == SAMPLES ? $LOOP_STEPS_LAST : $LOOP_STEPS, x, u);
    {
      $R norm = 0;
      int finite = 1;
      for (a = 0; a < $P_N; ++a) {
        finite = finite && isfinite(x[a]);
        if (FABS(x[a]) > norm) norm = FABS(x[a]);
      }
      for (a = 0; a < $P_K; ++a) {
        finite = finite && isfinite(ws.u[a]);
        if (FABS(ws.u[a]) > norm) norm = FABS(ws.u[a]);
      }
      if (!finite || (double)norm > 1e100) {
        diverged = 1;
        divergence_time = (double)t_next;
        status_name = "diverged";
        printf("stopped %.17g %s\n", (double)t_next, finite ? "|z|_inf above 1e100" : "non-finite state");
        break;
      }
    }
  }
  if (!diverged || previous_t >= window[1]) {
    printf("metric error_integral %.17g\n", (double)integral);
    printf("metric mean_abs_error %.17g\n", (double)(integral / (window[1] - window[0])));
  } else {
    printf("metric error_integral inf\nmetric mean_abs_error inf\n");
  }
  printf("metric max_abs_error %.17g\n", (double)max_error);
  printf("metric max_abs_output %.17g\n", (double)max_output);
  printf("metric final_output");
  for (a = 0; a < $P_K; ++a) printf(" %.17g", (double)final_y[a]);
  printf("\nmetric final_state");
  for (a = 0; a < $P_N; ++a) printf(" %.17g", (double)final_x[a]);
  printf("\nmetric peak_abs_input %.17g\n", (double)peak_u);
  printf("metric peak_abs_input_rate %.17g\n", (double)peak_rate);
  printf("metric input_limit_violation %.17g\n", (double)violation);
  printf("metric min_reciprocal_condition %.17g\n", (double)min_rcond);
  printf("metric status %s\n", status_name);
  printf("metric diverged %d\n", diverged);
  printf("metric divergence_time %.17g\n", divergence_time);
  return 0;
}
)";

const char* kEulerLoop = R"(    $P_plant_dynamics(x, u, k1);
    for (a = 0; a < $P_N; ++a) x[a] += h * k1[a];
)";

const char* kRk4Loop = R"(    const $R half = LIT(0.5) * h;
    $P_plant_dynamics(x, u, k1);
    for (a = 0; a < $P_N; ++a) stage[a] = x[a] + half * k1[a];
    $P_plant_dynamics(stage, u, k2);
    for (a = 0; a < $P_N; ++a) stage[a] = x[a] + half * k2[a];
    $P_plant_dynamics(stage, u, k3);
    for (a = 0; a < $P_N; ++a) stage[a] = x[a] + h * k3[a];
    $P_plant_dynamics(stage, u, k4);
    for (a = 0; a < $P_N; ++a) {
      x[a] += (h / LIT(6.0)) * (k1[a] + LIT(2.0) * k2[a] + LIT(2.0) * k3[a] + k4[a]);
    }
)";

const char* kViolation = R"(      {
        int finite = 1;
        for (a = 0; a < $P_N; ++a) finite = finite && isfinite(x[a]);
        for (a = 0; a < $P_K; ++a) finite = finite && isfinite(ws.u[a]);
        for (a = 0; finite && a < $P_K; ++a) {
          if (ws.u[a] - upper[a] > violation) violation = ws.u[a] - upper[a];
          if (lower[a] - ws.u[a] > violation) violation = lower[a] - ws.u[a];
        }
      }
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string List(const Vector& v, const ControllerLayout& l) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + CLiteral(v(i), l.precision);
  return out;
}

}  // namespace

std::string DemoSource(const ControllerLayout& l) {
  std::string text = Replace(kDemo, "$LOOP_BODY", l.rk4_loop ? kRk4Loop : kEulerLoop);
  text = Replace(text, "$LOOP_STEPS_LAST", std::to_string(l.loop_steps_last));
  text = Replace(text, "$LOOP_STEPS", std::to_string(l.loop_steps));
  text = Replace(text, "$LOOP", l.rk4_loop ? "rk4" : "euler");
  text = Replace(text, "$SAMPLES", std::to_string(l.samples));
  text = Replace(text, "$STRIDE", std::to_string(l.stride));
  text = Replace(text, "$X0", List(l.x0, l));
  text = Replace(text, "$U0", List(l.u0, l));
  text = Replace(text, "$T_FINAL", CLiteral(l.t_final, l.precision));
  Vector window(2);
  window << l.error_window[0], l.error_window[1];
  text = Replace(text, "$WINDOW", List(window, l));
  // input_limit_violation: max over the samples with finite x and u of u - upper, lower - u.
  text = Replace(text, "$BOX", l.box ? "  const $R lower[$P_K] = {" + List(l.lower, l) +
                                           "}, upper[$P_K] = {" + List(l.upper, l) + "};\n"
                                     : "");
  text = Replace(text, "$VIOLATION", l.box ? kViolation : "");
  return Instantiate(text, l);
}

std::string DemoCMakeLists(const ControllerLayout& l) {
  return Instantiate(R"(# The generated controller $P: a static library and the demo of its case, with nothing
# else than a C compiler and libm.
#   cmake -S . -B build && cmake --build build && ./build/$P_demo
cmake_minimum_required(VERSION 3.13)
project($P C)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
add_library($P STATIC $P.c)
target_include_directories($P PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_library(M_LIBRARY m)
if(M_LIBRARY)
  target_link_libraries($P PUBLIC ${M_LIBRARY})
endif()
add_executable($P_demo $P_demo.c)
target_link_libraries($P_demo PRIVATE $P)
)", l);
}

}  // namespace lookahead::codegen_internal
