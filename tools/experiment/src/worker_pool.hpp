#pragma once
// A small pool of std::jthreads that runs one loop at a time over the runner's vehicles. Items
// are claimed in chunks from a shared counter, the caller's thread claiming too, and the caller
// waits only for the items to be done, not for every thread to turn up: on this shared 2-core
// machine a thread the OS has not scheduled yet costs nothing (the others take its chunks), and
// one preempted mid-chunk delays only that chunk. Idle threads block on a condition variable
// instead of spinning, which OpenMP's default wait policy does at every barrier and which made
// two threads 4× slower than one while another process held a core.
// Which thread runs an item never changes what the item computes: the caller's items must write
// only their own slots.

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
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
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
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
    Job job;
    {
      std::lock_guard lock(mutex_);
      job = {++generation_, &fn, n, std::max(1, n / (8 * threads()))};
      job_ = job;
      remaining_.store(n);
      ticket_.store(job.generation << 32);
    }
    start_.notify_all();
    run_chunks(job, 0);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return remaining_.load() == 0; });
  }

 private:
  struct Job {
    std::uint64_t generation = 0;
    const std::function<void(int, int)>* fn = nullptr;
    int n = 0;
    int chunk = 1;
  };

  /// Claims chunks of `job` until none is left. The ticket holds the job's generation beside the
  /// next index, so a thread that wakes after its job has ended claims nothing of the next one.
  void run_chunks(const Job& job, int worker) {
    std::uint64_t ticket = ticket_.load();
    for (;;) {
      if ((ticket >> 32) != job.generation) return;
      const auto begin = static_cast<int>(ticket & 0xffffffffu);
      if (begin >= job.n) return;
      if (!ticket_.compare_exchange_weak(ticket, ticket + static_cast<std::uint64_t>(job.chunk))) continue;
      const int end = std::min(job.n, begin + job.chunk);
      for (int i = begin; i < end; ++i) (*job.fn)(i, worker);
      if (remaining_.fetch_sub(end - begin) == end - begin) {
        std::lock_guard lock(mutex_);
        done_.notify_one();
      }
      ticket = ticket_.load();
    }
  }

  void work(std::stop_token, int worker) {
    std::uint64_t seen = 0;
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_) return;
        seen = generation_;
        job = job_;
      }
      run_chunks(job, worker);
    }
  }

  std::mutex mutex_;
  std::condition_variable start_, done_;
  bool stopping_ = false;
  std::uint64_t generation_ = 0;
  Job job_;
  std::atomic<std::uint64_t> ticket_{0};  ///< generation << 32 | next index
  std::atomic<int> remaining_{0};         ///< items of the current job not yet done
  std::vector<std::jthread> workers_;     // last: joined before the rest is destroyed
};

}  // namespace flock::experiment
