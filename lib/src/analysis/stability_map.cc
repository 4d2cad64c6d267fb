#include "lookahead/analysis/stability_map.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "lookahead/core/validation.h"

namespace lookahead {

Matrix EvaluateOnGrid(const std::vector<double>& x, const std::vector<double>& y,
                      const GridFunctionFactory& factory, const StabilityMapOptions& options,
                      StabilityMapStatistics* statistics) {
  constexpr const char* kContext = "EvaluateOnGrid";
  if (x.empty()) ThrowInvalidArgument(kContext, "x size", "0", ">= 1");
  if (y.empty()) ThrowInvalidArgument(kContext, "y size", "0", ">= 1");
  if (static_cast<double>(x.size()) * static_cast<double>(y.size()) >
      static_cast<double>(kMaxGridPoints)) {
    ThrowInvalidArgument(kContext, "x size * y size",
                         std::to_string(x.size()) + " * " + std::to_string(y.size()),
                         "<= " + std::to_string(kMaxGridPoints));
  }
  if (options.threads < 0) {
    ThrowInvalidArgument(kContext, "threads", std::to_string(options.threads), ">= 0");
  }
  if (!factory) ThrowInvalidArgument(kContext, "factory", "empty", "a callable");
  const auto start = std::chrono::steady_clock::now();
  const long long rows = static_cast<long long>(x.size());
  int threads = options.threads > 0
                    ? options.threads
                    : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<long long>(threads, rows));

  // One function per worker, made here so that the factory need not be thread-safe.
  std::vector<GridFunction> functions;
  functions.reserve(threads);
  for (int w = 0; w < threads; ++w) functions.push_back(factory());

  Matrix values(x.size(), y.size());
  std::atomic<long long> next_row{0};
  std::atomic<long long> rows_done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;

  auto work = [&](int w) {
    GridFunction& f = functions[w];
    while (!failed.load(std::memory_order_relaxed)) {
      const long long i = next_row.fetch_add(1);
      if (i >= rows) return;
      try {
        for (std::size_t j = 0; j < y.size(); ++j) values(i, j) = f(x[i], y[j]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
        return;
      }
      rows_done.fetch_add(1);
    }
  };

  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  for (int w = 1; w < threads; ++w) workers.emplace_back(work, w);
  if (options.progress && threads > 1) {
    // The calling thread reports progress while the workers run, then joins as the last one.
    auto last_report = std::chrono::steady_clock::now();
    options.progress(0, rows);
    std::thread main_worker(work, 0);
    while (rows_done.load() < rows && !failed.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report >= options.progress_interval) {
        options.progress(rows_done.load(), rows);
        last_report = now;
      }
    }
    main_worker.join();
  } else {
    work(0);
  }
  for (std::thread& worker : workers) worker.join();
  if (first_error) std::rethrow_exception(first_error);
  if (options.progress) options.progress(rows_done.load(), rows);
  if (statistics != nullptr) {
    statistics->threads = threads;
    statistics->points = rows * static_cast<long long>(y.size());
    statistics->wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return values;
}

}  // namespace lookahead
