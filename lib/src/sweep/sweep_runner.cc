#include "lookahead/sweep/sweep_runner.h"

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "lookahead/core/interruption.h"
#include "lookahead/core/thread_cpu_time.h"
#include "lookahead/sweep/sweep_checkpoint.h"
#include "lookahead/sweep/sweep_progress.h"

namespace lookahead {
namespace {

SweepRow FailedRow(std::size_t index, std::size_t value_count, std::string reason,
                   const char* status = kSweepFailed) {
  SweepRow row;
  row.index = index;
  row.status = status;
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
  } catch (const InterruptedError& error) {  // stopped, not failed: said as such
    return FailedRow(point.index, value_count, error.what(), kSweepInterrupted);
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
      done_(errors_.size(), 0),
      stats_(errors_.size()),
      start_(std::chrono::steady_clock::now()) {
  auto shared_deliver = std::make_shared<std::function<void(SweepRow)>>(std::move(deliver));
  for (std::size_t t = 0; t < errors_.size(); ++t) {
    threads_.emplace_back([this, t, &grid, value_count, &evaluate, &queue, shared_deliver] {
      Work(t, grid, value_count, evaluate, queue, *shared_deliver);
    });
  }
}

// One thread's loop. Its figures are its own until it sets done_ (under the mutex), so that
// stats() reads them after Join without a race.
void SweepWorkers::Work(std::size_t t, const SweepGrid& grid, std::size_t value_count,
                        const SweepEvaluator& evaluate, SweepWorkQueue& queue,
                        const std::function<void(SweepRow)>& deliver) {
  SweepWorkerStats stats;
  try {
    while (const std::optional<std::size_t> index = queue.Pop()) {
      const auto begin = std::chrono::steady_clock::now();
      SweepRow row = EvaluateSweepPoint(evaluate, grid.Point(*index), value_count);
      stats.busy_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      ++stats.points;
      deliver(std::move(row));
    }
  } catch (...) {
    errors_[t] = std::current_exception();
  }
  stats.end_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  stats.cpu_seconds = ThreadCpuSeconds();
  std::lock_guard<std::mutex> lock(mutex_);
  stats_[t] = stats;
  done_[t] = 1;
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

std::vector<SweepWorkerStats> SweepWorkers::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

int DefaultSweepThreads() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) == 0) {
    return std::max(1, CPU_COUNT(&allowed));
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string SweepWorkersLine(const std::string& label, int rank,
                             const std::vector<SweepWorkerStats>& workers) {
  if (workers.empty()) return "";
  std::string points, busy, cpu;
  double first_idle = workers.front().end_seconds, last_idle = first_idle;
  char text[64];
  for (std::size_t t = 0; t < workers.size(); ++t) {
    const std::string plus = t == 0 ? "" : " + ";
    points += plus + std::to_string(workers[t].points);
    std::snprintf(text, sizeof(text), "%.2f", workers[t].busy_seconds);
    busy += plus + text;
    std::snprintf(text, sizeof(text), "%.2f", workers[t].cpu_seconds);
    cpu += plus + text;
    first_idle = std::min(first_idle, workers[t].end_seconds);
    last_idle = std::max(last_idle, workers[t].end_seconds);
  }
  std::snprintf(text, sizeof(text), ", first idle at %.2f s, last at %.2f s", first_idle,
                last_idle);
  return "[" + label + "] rank " + std::to_string(rank) + ": " +
         std::to_string(workers.size()) + (workers.size() == 1 ? " thread, " : " threads, ") +
         points + (points == "1" ? " point, busy " : " points, busy ") + busy + " s (CPU " +
         cpu + " s)" + text;
}

void ValidateSweepThreads(int threads) {
  if (threads < 0 || threads > kMaxSweepThreads) {
    throw std::invalid_argument("Invalid SweepRunOptions: threads = " + std::to_string(threads) +
                                "; must be >= 0 and <= " + std::to_string(kMaxSweepThreads));
  }
}

SweepResult RunSweep(const SweepGrid& grid, std::size_t value_count,
                     const SweepEvaluator& evaluate, const SweepRunOptions& options) {
  ValidateSweepThreads(options.threads);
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
  // is flushed) then never holds up the evaluations. It sleeps until a row arrives (no
  // polling: a wake-up per row, not one per half millisecond taken from the evaluations).
  std::mutex outbox_mutex;
  std::condition_variable outbox_ready;
  std::vector<SweepRow> outbox;
  result.threads = std::min<int>(
      result.threads, static_cast<int>(std::min<std::size_t>(std::max<std::size_t>(missing.size(), 1),
                                                             kMaxSweepThreads)));
  SweepWorkers workers(grid, value_count, evaluate, queue, result.threads,
                       [&](SweepRow row) {
                         {
                           std::lock_guard<std::mutex> lock(outbox_mutex);
                           outbox.push_back(std::move(row));
                         }
                         outbox_ready.notify_one();
                       });
  for (std::size_t taken = 0; taken < missing.size();) {
    // Read before the swap: every row a finished thread delivered is then taken below. The
    // timeout only matters when a thread stopped by an exception (Join rethrows it).
    const bool finished = workers.finished();
    std::vector<SweepRow> rows;
    {
      std::unique_lock<std::mutex> lock(outbox_mutex);
      if (!finished) {
        outbox_ready.wait_for(lock, std::chrono::milliseconds(100),
                              [&] { return !outbox.empty(); });
      }
      rows.swap(outbox);
    }
    taken += rows.size();
    for (SweepRow& row : rows) collector.Add(std::move(row));
    if (finished) break;
  }
  workers.Join();
  if (progress) progress->Finish();
  result.rows = collector.Rows();
  result.workers = workers.stats();
  return result;
}

}  // namespace lookahead
