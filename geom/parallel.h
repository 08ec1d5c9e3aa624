#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

namespace thrustspace::geom {

// Calls work(k) once for each k in [0, count), on `threads` threads (0: one per core; the calling
// thread is one of them, none more than count). After each call, progress(done, count), one call
// at a time from any of the threads. The first exception a call throws stops the threads taking
// further indices and is rethrown here; `cancel`, when set, stops them too (no exception).
// `worker_exit` runs on each thread started here just before it ends (not on the caller's): to
// free what a library keeps per thread.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work,
                  const std::function<void(std::size_t, std::size_t)>& progress = {},
                  const std::atomic<bool>* cancel = nullptr,
                  const std::function<void()>& worker_exit = {});

}  // namespace thrustspace::geom
