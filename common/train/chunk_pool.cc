#include "common/train/chunk_pool.h"

namespace dcada::train {

ChunkPool::ChunkPool(int threads) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this] { Work(); });
}

ChunkPool::~ChunkPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

bool ChunkPool::Next(int* index) {
  // called with mu_ held
  if (task_ == nullptr || next_ >= total_) return false;
  *index = next_++;
  return true;
}

void ChunkPool::Run(int n, const std::function<void(int)>& task) {
  std::unique_lock<std::mutex> lock(mu_);
  task_ = &task;
  total_ = n;
  next_ = 0;
  finished_ = 0;
  error_ = nullptr;
  ++generation_;
  start_cv_.notify_all();
  // the calling thread works too
  int index = 0;
  while (Next(&index)) {
    lock.unlock();
    try {
      task(index);
    } catch (...) {
      lock.lock();
      if (!error_) error_ = std::current_exception();
      lock.unlock();
    }
    lock.lock();
    ++finished_;
  }
  done_cv_.wait(lock, [&] { return finished_ == total_; });
  task_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void ChunkPool::Work() {
  long seen = 0;
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    int index = 0;
    while (Next(&index)) {
      const auto* task = task_;
      lock.unlock();
      try {
        (*task)(index);
      } catch (...) {
        lock.lock();
        if (!error_) error_ = std::current_exception();
        lock.unlock();
      }
      lock.lock();
      ++finished_;
      if (finished_ == total_) done_cv_.notify_all();
    }
  }
}

}  // namespace dcada::train
