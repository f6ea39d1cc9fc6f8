#include "flow/worker_pool.h"

#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>

namespace tetrapore {
namespace {

class WorkerPool {
 public:
  explicit WorkerPool(pid_t pid) : pid_(pid) {}
  pid_t pid() const { return pid_; }

  bool run(std::int64_t blocks, int threads, const std::function<void(std::int64_t)>& job) {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true)) return false;
    {
      std::lock_guard<std::mutex> guard(lock_);
      // Detached: the pool lives as long as the process, and a forked child,
      // which has none of them, makes a pool of its own (see `pool`).
      try {
        for (; workers_ < threads - 1; ++workers_) {
          const int id = workers_;
          std::thread([this, id] { loop(id); }).detach();
        }
      } catch (const std::system_error&) {
        busy_ = false;  // no more threads to be had: the caller runs the loop itself
        return false;
      }
      job_ = &job;
      blocks_ = blocks;
      next_ = 0;
      asked_ = threads - 1;
      finished_ = 0;
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    work();
    spin([&] { return finished_ == asked_; });
    std::exception_ptr error;
    {
      std::unique_lock<std::mutex> guard(lock_);
      done_.wait(guard, [&] { return finished_ == asked_; });
      error = error_;
      job_ = nullptr;
    }
    busy_ = false;
    if (error) std::rethrow_exception(error);
    return true;
  }

 private:
  /// Takes blocks of the current job until none is left.
  void work() {
    for (std::int64_t b; (b = next_.fetch_add(1)) < blocks_;) {
      try {
        (*job_)(b);
      } catch (...) {
        std::lock_guard<std::mutex> guard(lock_);
        if (!error_) error_ = std::current_exception();
        next_ = blocks_;
      }
    }
  }

  /// Yields up to kSpins times until `ready`: loops follow each other within
  /// microseconds, faster than a sleeping thread wakes.
  template <class Ready>
  static void spin(Ready&& ready) {
    constexpr int kSpins = 200;
    for (int k = 0; k < kSpins && !ready(); ++k) std::this_thread::yield();
  }

  void loop(int id) {
    std::uint64_t seen = 0;
    for (;;) {
      spin([&] { return generation_ != seen; });
      std::unique_lock<std::mutex> guard(lock_);
      wake_.wait(guard, [&] { return generation_ != seen; });
      seen = generation_;
      if (id >= asked_) continue;
      guard.unlock();
      work();
      guard.lock();
      if (++finished_ == asked_) done_.notify_one();
    }
  }

  const pid_t pid_;
  std::atomic<bool> busy_{false};
  std::mutex lock_;
  std::condition_variable wake_, done_;
  int workers_ = 0;
  // Read outside the lock while spinning, written under it.
  std::atomic<int> asked_{0}, finished_{0};
  std::atomic<std::uint64_t> generation_{0};
  const std::function<void(std::int64_t)>* job_ = nullptr;
  std::int64_t blocks_ = 0;
  std::atomic<std::int64_t> next_{0};
  std::exception_ptr error_;
};

/// The process's pool, made on first use and again in a forked child (whose
/// copy of the parent's pool has no threads). Never freed: its workers sleep
/// on it until the process ends.
WorkerPool& pool() {
  static std::mutex made;
  static WorkerPool* current = nullptr;
  std::lock_guard<std::mutex> guard(made);
  const pid_t pid = getpid();
  if (current == nullptr || current->pid() != pid) current = new WorkerPool(pid);
  return *current;
}

}  // namespace

bool run_on_pool(std::int64_t blocks, int threads,
                 const std::function<void(std::int64_t)>& job) {
  return pool().run(blocks, threads, job);
}

}  // namespace tetrapore
