// Independent pieces of work on a few threads, with the results and errors
// of one thread: each index is done whole by one thread and writes only its
// own outputs, so the bits do not depend on the threads or their order.
#ifndef AZT_IO_PARALLEL_H_
#define AZT_IO_PARALLEL_H_

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace azt {

// Calls work(i) for i = 0 .. count - 1 on up to max_threads threads (the
// calling one included; never more than the hardware threads), indices
// taken in increasing order. An exception thrown by work(i) is rethrown
// after all threads ended, the one of the lowest index, as a loop in order
// would have thrown it (the indices after it were done all the same).
template <typename Work>
void ForEachIndex(std::size_t count, Work&& work, int max_threads = 2) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  auto run = [&]() {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        work(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const std::size_t hardware =
      std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::min<std::size_t>(
      {count, hardware, static_cast<std::size_t>(std::max(1, max_threads))});
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace azt

#endif  // AZT_IO_PARALLEL_H_
