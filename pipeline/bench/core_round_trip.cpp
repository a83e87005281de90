// Core-to-core round trip: one cache line bounced between a thread pinned to CPU 0 and one
// pinned to CPU 1 (an atomic counter each side advances in turn), nanoseconds per round trip,
// the median of 5 runs of 100,000 round trips. What a line written by one thread and then used
// by the other costs on this machine; the benches print it beside the parallel capacity
// (docs/performance.md, "Why two threads buy nothing here"). Prints "null" with fewer than two
// CPUs or when the threads cannot be pinned.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace {

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

alignas(64) std::atomic<long> turn{0};

// One run: ns per round trip, or a negative number when CPU 1 cannot be used.
double run(long n) {
  turn.store(0);
  std::atomic<bool> pinned{true};
  std::thread other([&] {
    if (!pin(1)) pinned = false;
    for (long i = 0; i < n; ++i) {
      while (turn.load(std::memory_order_acquire) != 2 * i + 1) {
        if (!pinned) return;
      }
      turn.store(2 * i + 2, std::memory_order_release);
    }
  });
  if (!pin(0)) pinned = false;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < n && pinned; ++i) {
    turn.store(2 * i + 1, std::memory_order_release);
    while (turn.load(std::memory_order_acquire) != 2 * i + 2) {
      if (!pinned) break;
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  other.join();
  if (!pinned) return -1.0;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(n);
}

}  // namespace

int main() {
  if (std::thread::hardware_concurrency() < 2) {
    std::puts("null");
    return 0;
  }
  std::vector<double> ns;
  for (int r = 0; r < 5; ++r) {
    const double t = run(100000);
    if (t < 0) {
      std::puts("null");
      return 0;
    }
    ns.push_back(t);
  }
  std::sort(ns.begin(), ns.end());
  std::printf("%.0f\n", ns[2]);
  return 0;
}
