// inbox.hpp: test helper collecting samples handed over by a Reader callback.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

namespace twr::comm::test {

template <class T>
class Inbox {
 public:
  // The Reader callback: stores a copy (listener thread).
  void push(const T& sample) {
    {
      const std::lock_guard lock(mutex_);
      samples_.push_back(sample);
    }
    cv_.notify_all();
  }
  auto callback() {
    return [this](const T& sample) { push(sample); };
  }
  // Waits until at least n samples arrived; false on timeout.
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return samples_.size() >= n; });
  }
  std::vector<T> samples() const {
    const std::lock_guard lock(mutex_);
    return samples_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> samples_;
};

}  // namespace twr::comm::test
