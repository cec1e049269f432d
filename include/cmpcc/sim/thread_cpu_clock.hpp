#pragma once
/// @file
/// The calling thread's CPU time, next to the wall clock around a planner step: a step that
/// took long on the wall clock but not on this one was preempted, not slow.

namespace cmpcc::sim {

/// CPU time consumed by the calling thread so far (CLOCK_THREAD_CPUTIME_ID), in microseconds.
/// Only differences are meaningful. Resolution: the kernel's (ns on Linux); NaN where the clock
/// is not available.
double threadCpuTimeUs();

}  // namespace cmpcc::sim
