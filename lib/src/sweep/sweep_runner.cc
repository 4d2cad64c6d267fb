#include "lookahead/sweep/sweep_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "lookahead/sweep/sweep_checkpoint.h"
#include "lookahead/sweep/sweep_progress.h"

namespace lookahead {
namespace {

SweepRow FailedRow(std::size_t index, std::size_t value_count, std::string reason) {
  SweepRow row;
  row.index = index;
  row.status = kSweepFailed;
  row.values.assign(value_count, std::numeric_limits<double>::quiet_NaN());
  row.reason = std::move(reason);
  return row;
}

}  // namespace

SweepRow EvaluateSweepPoint(const SweepEvaluator& evaluate, const SweepPoint& point,
                            std::size_t value_count) {
  SweepRow row;
  try {
    row = evaluate(point);
  } catch (const std::exception& error) {
    return FailedRow(point.index, value_count, error.what());
  } catch (...) {
    return FailedRow(point.index, value_count, "unknown exception");
  }
  row.index = point.index;
  if (row.values.size() != value_count) {
    return FailedRow(point.index, value_count,
                     "the evaluator returned " + std::to_string(row.values.size()) +
                         " values instead of " + std::to_string(value_count));
  }
  return row;
}

SweepWorkers::SweepWorkers(const SweepGrid& grid, std::size_t value_count,
                           const SweepEvaluator& evaluate, SweepWorkQueue& queue, int threads,
                           std::function<void(SweepRow)> deliver)
    : errors_(static_cast<std::size_t>(std::max(threads, 1))),
      done_(static_cast<std::size_t>(std::max(threads, 1)), 0) {
  auto shared_deliver = std::make_shared<std::function<void(SweepRow)>>(std::move(deliver));
  for (std::size_t t = 0; t < errors_.size(); ++t) {
    threads_.emplace_back([this, t, &grid, value_count, &evaluate, &queue, shared_deliver] {
      try {
        while (const std::optional<std::size_t> index = queue.Pop()) {
          (*shared_deliver)(EvaluateSweepPoint(evaluate, grid.Point(*index), value_count));
        }
      } catch (...) {
        errors_[t] = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      done_[t] = 1;
    });
  }
}

SweepWorkers::~SweepWorkers() {
  for (std::thread& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
}

void SweepWorkers::Join() {
  for (std::thread& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
  for (const std::exception_ptr& error : errors_) {
    if (error) std::rethrow_exception(error);
  }
}

bool SweepWorkers::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (char done : done_) {
    if (!done) return false;
  }
  return true;
}

int DefaultSweepThreads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

SweepResult RunSweep(const SweepGrid& grid, std::size_t value_count,
                     const SweepEvaluator& evaluate, const SweepRunOptions& options) {
  if (options.threads < 0) {
    throw std::invalid_argument("Invalid SweepRunOptions: threads = " +
                                std::to_string(options.threads) + "; must be >= 0");
  }
  std::optional<SweepCheckpoint> checkpoint;
  if (options.checkpoint) {
    checkpoint.emplace(*options.checkpoint, options.fingerprint, value_count, grid.size());
  }
  SweepResult result;
  result.resumed = checkpoint ? checkpoint->resumed().size() : 0;
  result.threads = options.threads > 0 ? options.threads : DefaultSweepThreads();
  std::optional<SweepProgress> progress;
  if (options.progress) {
    progress.emplace(*options.progress, options.label, grid.size(), result.resumed);
  }
  SweepCollector collector(grid.size(), value_count, checkpoint ? &*checkpoint : nullptr,
                           progress ? &*progress : nullptr);
  const std::vector<std::size_t> missing = collector.Missing();
  result.computed = missing.size();
  SweepWorkQueue queue(missing);
  // The threads hand their rows to this thread, which checkpoints them: a slow disk (each row
  // is flushed) then never holds up the evaluations.
  std::mutex outbox_mutex;
  std::vector<SweepRow> outbox;
  SweepWorkers workers(grid, value_count, evaluate, queue,
                       std::min<int>(result.threads, static_cast<int>(std::max<std::size_t>(
                                                         missing.size(), 1))),
                       [&](SweepRow row) {
                         std::lock_guard<std::mutex> lock(outbox_mutex);
                         outbox.push_back(std::move(row));
                       });
  for (bool last = false; !last;) {
    last = workers.finished();  // read before draining: rows delivered before it are taken
    std::vector<SweepRow> rows;
    {
      std::lock_guard<std::mutex> lock(outbox_mutex);
      rows.swap(outbox);
    }
    for (SweepRow& row : rows) collector.Add(std::move(row));
    if (rows.empty() && !last) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  workers.Join();
  if (progress) progress->Finish();
  result.rows = collector.Rows();
  return result;
}

}  // namespace lookahead
