#pragma once
/// @file
/// The calling thread's CPU time, for compute-per-step figures that other threads' load on
/// the machine does not inflate.

namespace lookahead {

/// Seconds of CPU the calling thread has used (CLOCK_THREAD_CPUTIME_ID; 0 where the clock is
/// missing).
double ThreadCpuSeconds();

}  // namespace lookahead
