#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dcada::train {

/// A fixed set of worker threads that run `n` independent tasks and wait for all of them.
/// Which thread runs a task never changes a result: tasks write disjoint outputs.
class ChunkPool {
 public:
  explicit ChunkPool(int threads);
  ~ChunkPool();
  ChunkPool(const ChunkPool&) = delete;
  ChunkPool& operator=(const ChunkPool&) = delete;

  /// Runs task(0) ... task(n - 1) on the workers (and the calling thread) and returns when all
  /// are done. The first exception thrown by a task is rethrown here.
  void Run(int n, const std::function<void(int)>& task);

 private:
  void Work();
  bool Next(int* index);

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* task_ = nullptr;
  int total_ = 0;
  int next_ = 0;
  int finished_ = 0;
  long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace dcada::train
