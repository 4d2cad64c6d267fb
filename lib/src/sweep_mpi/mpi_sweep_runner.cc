#include "lookahead/sweep/mpi_sweep_runner.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "lookahead/sweep/sweep_checkpoint.h"
#include "lookahead/sweep/sweep_collector.h"
#include "lookahead/sweep/sweep_progress.h"
#include "lookahead/sweep/sweep_work_queue.h"

namespace lookahead {
namespace {

// Message tags: a worker asks for points (one int: how many), rank 0 replies with indices
// (uint64; none: no more work), a worker sends a finished row (EncodeSweepRow's text).
constexpr int kTagRequest = 1;
constexpr int kTagWork = 2;
constexpr int kTagRow = 3;

// The main threads poll MPI and their queues. After a poll that finds nothing they sleep, each
// time twice as long, from kPollSleepMin up to kPollSleepMax; a message starts again from the
// shortest. While the threads compute that is about one wake-up per millisecond instead of two
// (a fixed half millisecond; measured on 2 ranks x 400 pendulum points: the CPU time beside the
// evaluations 0.80 s -> 0.71-0.74 s, the wall time no longer), and bursts of messages are still
// answered at once. (A longer top sleep, 4 ms, left the worker rank waiting for points.)
constexpr auto kPollSleepMin = std::chrono::microseconds(100);
constexpr auto kPollSleepMax = std::chrono::microseconds(1000);
// A worker rank keeps this much work per thread queued (at least 1 point; more queued makes a
// longer tail when points cost much more than others): the round trip of a request, up to a
// top sleep of each main thread and two more, then never leaves a thread idle.
constexpr double kAheadSeconds = 4e-6 * static_cast<double>(kPollSleepMax.count());
constexpr std::size_t kMaxAheadPerThread = 256;

class PollPause {
 public:
  void Reset() { pause_ = kPollSleepMin; }
  void Wait() {
    std::this_thread::sleep_for(pause_);
    pause_ = std::min(2 * pause_, std::chrono::microseconds(kPollSleepMax));
  }

 private:
  std::chrono::microseconds pause_ = kPollSleepMin;
};

void Check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI call failed: ") + call);
}

std::optional<MPI_Status> Probe(int source, int tag) {
  int flag = 0;
  MPI_Status status;
  Check(MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
  if (!flag) return std::nullopt;
  return status;
}

void SendIndices(int rank, const std::vector<std::size_t>& indices) {
  std::vector<std::uint64_t> message(indices.begin(), indices.end());
  Check(MPI_Send(message.data(), static_cast<int>(message.size()), MPI_UINT64_T, rank, kTagWork,
                 MPI_COMM_WORLD),
        "MPI_Send(work)");
}

std::vector<std::size_t> ReceiveIndices(const MPI_Status& probed) {
  int count = 0;
  Check(MPI_Get_count(&probed, MPI_UINT64_T, &count), "MPI_Get_count");
  std::vector<std::uint64_t> message(static_cast<std::size_t>(count));
  Check(MPI_Recv(message.data(), count, MPI_UINT64_T, probed.MPI_SOURCE, kTagWork, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv(work)");
  return std::vector<std::size_t>(message.begin(), message.end());
}

std::string ReceiveText(const MPI_Status& probed) {
  int count = 0;
  Check(MPI_Get_count(&probed, MPI_CHAR, &count), "MPI_Get_count");
  std::string text(static_cast<std::size_t>(count), '\0');
  Check(MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, kTagRow, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv(row)");
  return text;
}

// Rank 0: local threads and remote requests share the queue of pending points; the loop ends
// when every row is in and every other rank has been told that no work is left.
std::vector<SweepWorkerStats> ServePoints(const MpiSession& session, const SweepGrid& grid,
                                          std::size_t value_count,
                                          const SweepEvaluator& evaluate, int threads,
                                          SweepCollector& collector) {
  SweepWorkQueue queue(collector.Missing());
  SweepWorkers workers(grid, value_count, evaluate, queue, threads,
                       [&collector](SweepRow row) { collector.Add(std::move(row)); });
  std::vector<char> told_done(static_cast<std::size_t>(session.size()), 0);
  int ranks_told = 0;
  PollPause pause;
  while (!(collector.complete() && ranks_told == session.size() - 1)) {
    const std::optional<MPI_Status> probed = Probe(MPI_ANY_SOURCE, MPI_ANY_TAG);
    if (!probed) {
      pause.Wait();
      continue;
    }
    pause.Reset();
    const int source = probed->MPI_SOURCE;
    if (probed->MPI_TAG == kTagRequest) {
      int wanted = 0;
      Check(MPI_Recv(&wanted, 1, MPI_INT, source, kTagRequest, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "MPI_Recv(request)");
      const std::vector<std::size_t> taken =
          queue.TryTake(static_cast<std::size_t>(std::max(wanted, 1)));
      SendIndices(source, taken);
      if (taken.empty() && !told_done[static_cast<std::size_t>(source)]) {
        told_done[static_cast<std::size_t>(source)] = 1;
        ++ranks_told;
      }
    } else if (probed->MPI_TAG == kTagRow) {
      collector.Add(DecodeSweepRow(ReceiveText(*probed), value_count));
    } else {
      throw std::runtime_error("unexpected MPI message tag " + std::to_string(probed->MPI_TAG));
    }
  }
  workers.Join();
  return workers.stats();
}

void ExchangeWithRankZero(SweepWorkQueue& queue, const SweepWorkers& workers,
                          std::mutex& outbox_mutex, std::vector<SweepRow>& outbox, int threads);

// Another rank: asks for points while its queue runs low, evaluates them on its threads and
// sends each row to rank 0; ends once rank 0 has no more work and every row is sent.
std::vector<SweepWorkerStats> WorkOnPoints(const SweepGrid& grid, std::size_t value_count,
                                           const SweepEvaluator& evaluate, int threads) {
  SweepWorkQueue queue;
  std::mutex outbox_mutex;
  std::vector<SweepRow> outbox;
  SweepWorkers workers(grid, value_count, evaluate, queue, threads, [&](SweepRow row) {
    std::lock_guard<std::mutex> lock(outbox_mutex);
    outbox.push_back(std::move(row));
  });
  try {
    ExchangeWithRankZero(queue, workers, outbox_mutex, outbox, threads);
  } catch (...) {
    if (!queue.closed()) queue.Close();  // lets the threads end, so that they can be joined
    throw;
  }
  workers.Join();
  return workers.stats();
}

// The points per thread a worker rank keeps queued: kAheadSeconds of work at the mean time
// per point so far (`sent` rows in `seconds` on `threads` threads), at least 1.
std::size_t AheadPerThread(std::size_t sent, double seconds, int threads) {
  if (sent == 0 || seconds <= 0.0) return 1;
  const double per_point = seconds * threads / static_cast<double>(sent);
  const double wanted = std::ceil(kAheadSeconds / per_point);
  return std::clamp<std::size_t>(
      static_cast<std::size_t>(std::min(wanted, static_cast<double>(kMaxAheadPerThread))), 1,
      kMaxAheadPerThread);
}

// The worker rank's main loop (see WorkOnPoints): sends finished rows, asks for points when
// fewer than AheadPerThread x threads wait (for one point per thread more than that; with
// points of 4 ms or more: below `threads`, for 2 x threads), and ends when rank 0 has no more
// work, the threads are done and every row is sent.
void ExchangeWithRankZero(SweepWorkQueue& queue, const SweepWorkers& workers,
                          std::mutex& outbox_mutex, std::vector<SweepRow>& outbox, int threads) {
  bool requested = false;
  bool no_more_work = false;
  std::size_t sent = 0;
  const auto start = std::chrono::steady_clock::now();
  PollPause pause;
  for (;;) {
    bool busy = false;
    std::vector<SweepRow> finished;
    {
      std::lock_guard<std::mutex> lock(outbox_mutex);
      finished.swap(outbox);
    }
    for (const SweepRow& row : finished) {
      const std::string text = EncodeSweepRow(row);
      Check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagRow,
                     MPI_COMM_WORLD),
            "MPI_Send(row)");
      ++sent;
      busy = true;
    }
    const std::size_t ahead =
        static_cast<std::size_t>(threads) *
        AheadPerThread(sent, std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                                           start).count(),
                       threads);
    if (!no_more_work && !requested && queue.size() < ahead) {
      const int count = static_cast<int>(ahead + static_cast<std::size_t>(threads) -
                                         queue.size());
      Check(MPI_Send(&count, 1, MPI_INT, 0, kTagRequest, MPI_COMM_WORLD), "MPI_Send(request)");
      requested = true;
      busy = true;  // the answer comes soon: poll for it from the shortest sleep
    }
    if (requested) {
      if (const std::optional<MPI_Status> probed = Probe(0, kTagWork)) {
        const std::vector<std::size_t> indices = ReceiveIndices(*probed);
        requested = false;
        busy = true;
        if (indices.empty()) {
          no_more_work = true;
          queue.Close();
        } else {
          queue.Push(indices);
        }
      }
    }
    if (no_more_work && workers.finished()) {
      std::lock_guard<std::mutex> lock(outbox_mutex);
      if (outbox.empty()) break;
      continue;
    }
    if (busy) {
      pause.Reset();
    } else {
      pause.Wait();
    }
  }
}

// OpenMPI with every rank on this machine: the ob1 layer over shared memory instead of UCX,
// whose start costs about 0.25 s of wall time per run on the 2-core machine (MPI_Init of two
// ranks 0.52-0.58 s -> 0.28-0.36 s, measured) and which adds nothing within one machine. Only
// when the launcher says so (OMPI_COMM_WORLD_LOCAL_SIZE == OMPI_COMM_WORLD_SIZE) and the
// user chose no PML in the environment (OMPI_MCA_pml set is kept). Before MPI_Init, which
// reads it, and before any thread exists.
void PreferSharedMemoryOnOneMachine() {
  const char* world = std::getenv("OMPI_COMM_WORLD_SIZE");
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  if (!world || !local || std::string(world) != local) return;
  setenv("OMPI_MCA_pml", "ob1", 0);
}

}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  PreferSharedMemoryOnOneMachine();
  int provided = 0;
  Check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("the MPI library does not support MPI_THREAD_FUNNELED");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

int MpiSession::BroadcastStatus(int status) const {
  Check(MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return status;
}

MpiSweepAborted::MpiSweepAborted(int status)
    : std::runtime_error("rank 0 stopped before the sweep (exit status " +
                         std::to_string(status) + ")"),
      status_(status) {}

SweepResult RunSweepMpi(const MpiSession& session, const SweepGrid& grid,
                        std::size_t value_count, const SweepEvaluator& evaluate,
                        const SweepRunOptions& options) {
  ValidateSweepThreads(options.threads);
  SweepResult result;
  result.ranks = session.size();
  // By default the machine's cores over its ranks, and no more than this rank may run on:
  // OpenMPI binds each of up to 2 ranks to one core, where a second thread would only share it.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  result.threads =
      options.threads > 0
          ? options.threads
          : std::max(1, std::min(DefaultSweepThreads(), cores / std::max(1, session.local_size())));
  if (session.rank() != 0) {
    if (const int status = session.BroadcastStatus(0); status != 0) throw MpiSweepAborted(status);
    result.workers = WorkOnPoints(grid, value_count, evaluate, result.threads);
    return result;
  }
  std::optional<SweepCheckpoint> checkpoint;
  try {
    if (options.checkpoint) {
      checkpoint.emplace(*options.checkpoint, options.fingerprint, value_count, grid.size());
    }
  } catch (const std::invalid_argument&) {
    session.BroadcastStatus(2);
    throw;
  } catch (...) {
    session.BroadcastStatus(1);
    throw;
  }
  session.BroadcastStatus(0);
  result.resumed = checkpoint ? checkpoint->resumed().size() : 0;
  std::optional<SweepProgress> progress;
  if (options.progress) {
    progress.emplace(*options.progress, options.label, grid.size(), result.resumed);
  }
  SweepCollector collector(grid.size(), value_count, checkpoint ? &*checkpoint : nullptr,
                           progress ? &*progress : nullptr);
  result.computed = grid.size() - collector.done();
  try {
    result.workers =
        ServePoints(session, grid, value_count, evaluate, result.threads, collector);
  } catch (const std::exception& error) {
    std::cerr << options.label << ": " << error.what() << " (aborting every rank)\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (progress) progress->Finish();
  result.rows = collector.Rows();
  return result;
}

}  // namespace lookahead
