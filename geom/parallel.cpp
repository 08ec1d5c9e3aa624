#include "geom/parallel.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace thrustspace::geom {

void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work,
                  const std::function<void(std::size_t, std::size_t)>& progress,
                  const std::atomic<bool>* cancel, const std::function<void()>& worker_exit) {
  std::atomic<std::size_t> next{0}, finished{0};
  std::mutex progress_mutex, failure_mutex;
  std::exception_ptr failure;
  const auto run = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < count;) {
      if (cancel && cancel->load()) return;
      try {
        work(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;
        return;
      }
      const std::size_t done = ++finished;
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress(done, count);
      }
    }
  };
  const std::size_t wanted = threads > 0
                                 ? static_cast<std::size_t>(threads)
                                 : std::max<std::size_t>(1, std::thread::hardware_concurrency());
  const std::size_t used = std::max<std::size_t>(1, std::min(count, wanted));
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < used; ++t) {
    workers.emplace_back([&] {
      run();
      if (worker_exit) worker_exit();
    });
  }
  run();
  for (std::thread& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace thrustspace::geom
