// The one deterministic worker pool: every parallel loop of the project (collection, rendering,
// evaluation) runs through OrderedParallel, so results never depend on the thread count.
//
// Work item i is a pure function of i (and of what the caller captured); each worker thread has
// its own context (a World, a Renderer, a Policy, ...) made by make(). Results reach consume() on
// the calling thread in input order, however the threads interleave.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace pg::rollout {

// Runs `work(ctx, i, cancel)` for i in [0, n) on `threads` workers (ctx = make() once per
// worker) and calls `consume(i, result)` on the calling thread for i = 0, 1, ... in order. At most
// `window` results wait beyond the last consumed one (bounds memory; window >= 1). The first
// exception in input order — thrown by make, work or consume — is rethrown after every worker
// has stopped; `cancel` turns true when a failure makes further work useless, so long work
// items may check it and return early.
template <class Make, class Work, class Consume>
void OrderedParallel(int64_t n, int threads, int64_t window, Make make, Work work, Consume consume) {
  using Ctx = decltype(make());
  using Result = decltype(work(std::declval<Ctx&>(), int64_t{0}, std::declval<const std::atomic<bool>&>()));
  if (n <= 0) return;
  threads = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, n)));
  window = std::max<int64_t>(1, window);
  struct Slot {
    std::optional<Result> value;
    std::exception_ptr error;
    bool ready = false;
  };
  std::vector<Slot> slots(static_cast<size_t>(n));
  std::mutex mu;
  std::condition_variable cv;
  int64_t next = 0, consumed = 0;
  bool stop = false;
  std::atomic<bool> cancel{false};

  auto worker = [&] {
    std::optional<Ctx> ctx;
    std::exception_ptr make_error;
    try {
      ctx.emplace(make());
    } catch (...) {
      make_error = std::current_exception();
    }
    while (true) {
      int64_t i;
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return stop || next >= n || next < consumed + window; });
        if (stop || next >= n) return;
        i = next++;
      }
      Slot s;
      if (make_error) {
        s.error = make_error;
      } else {
        try {
          s.value.emplace(work(*ctx, i, cancel));
        } catch (...) {
          s.error = std::current_exception();
        }
      }
      std::lock_guard<std::mutex> lock(mu);
      if (s.error) stop = true;  // items before i are claimed and finish; later ones are not needed
      s.ready = true;
      slots[static_cast<size_t>(i)] = std::move(s);
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(threads));
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);

  std::exception_ptr failure;
  for (int64_t i = 0; i < n && !failure; ++i) {
    Slot s;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] { return slots[static_cast<size_t>(i)].ready; });
      s = std::move(slots[static_cast<size_t>(i)]);
      slots[static_cast<size_t>(i)] = Slot();
    }
    if (s.error) {
      failure = s.error;
      break;
    }
    try {
      consume(i, std::move(*s.value));
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mu);
    ++consumed;
    cv.notify_all();
  }
  {
    std::lock_guard<std::mutex> lock(mu);
    stop = true;
    if (failure) cancel = true;
    cv.notify_all();
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

// All results in input order.
template <class Make, class Work>
auto ParallelMap(int64_t n, int threads, Make make, Work work) {
  using Ctx = decltype(make());
  using Result = decltype(work(std::declval<Ctx&>(), int64_t{0}, std::declval<const std::atomic<bool>&>()));
  std::vector<Result> out;
  out.reserve(static_cast<size_t>(std::max<int64_t>(0, n)));
  OrderedParallel(n, threads, std::max<int64_t>(1, n), make, work, [&](int64_t, Result&& r) { out.push_back(std::move(r)); });
  return out;
}

}  // namespace pg::rollout
