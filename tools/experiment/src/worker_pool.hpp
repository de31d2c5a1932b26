#pragma once
// A small pool of std::jthreads that runs one loop at a time over the runner's vehicles. Items
// are claimed in chunks from a shared counter, so a thread the OS takes away (this 2-core machine
// is shared) delays only its current chunk, not a fixed half of the swarm; and idle threads block
// on a condition variable instead of spinning, which OpenMP's default wait policy does at every
// barrier and which made two threads 4× slower than one while another process held a core.
// Which thread runs an item never changes what the item computes: the caller's items must write
// only their own slots.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace flock::experiment {

class WorkerPool {
 public:
  /// `threads` in all, the caller's included (threads − 1 are started).
  explicit WorkerPool(int threads) {
    for (int w = 1; w < threads; ++w)
      workers_.emplace_back([this, w](std::stop_token stop) { work(stop, w); });
  }
  ~WorkerPool() {
    for (auto& t : workers_) t.request_stop();
    {
      std::lock_guard lock(mutex_);
      ++generation_;
    }
    start_.notify_all();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// fn(i, worker) for every i in [0, n), worker in [0, threads()); returns when all are done.
  void for_each(int n, const std::function<void(int, int)>& fn) {
    if (workers_.empty() || n <= 1) {
      for (int i = 0; i < n; ++i) fn(i, 0);
      return;
    }
    {
      std::lock_guard lock(mutex_);
      fn_ = &fn;
      n_ = n;
      chunk_ = std::max(1, n / (8 * threads()));
      next_.store(0);
      busy_ = static_cast<int>(workers_.size());
      ++generation_;
    }
    start_.notify_all();
    run_chunks(0);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return busy_ == 0; });
    fn_ = nullptr;
  }

 private:
  void run_chunks(int worker) {
    for (int begin = next_.fetch_add(chunk_); begin < n_; begin = next_.fetch_add(chunk_))
      for (int i = begin; i < std::min(n_, begin + chunk_); ++i) (*fn_)(i, worker);
  }

  void work(std::stop_token stop, int worker) {
    unsigned long seen = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        start_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (stop.stop_requested()) return;
      }
      run_chunks(worker);
      std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable start_, done_;
  unsigned long generation_ = 0;
  const std::function<void(int, int)>* fn_ = nullptr;
  int n_ = 0, chunk_ = 1, busy_ = 0;
  std::atomic<int> next_{0};
  std::vector<std::jthread> workers_;  // last: stopped and joined before the rest is destroyed
};

}  // namespace flock::experiment
