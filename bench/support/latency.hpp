#pragma once
// Per-iteration latency statistics for Google Benchmark: median, 99th percentile and worst
// iteration, reported as counters (microseconds) next to the mean that Google Benchmark prints.
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

namespace reflexplan::bench {

class Latency {
 public:
  explicit Latency(benchmark::State& state) : state_(state) { samples_.reserve(1 << 20); }
  template <typename F>
  void time(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    if (samples_.size() < samples_.capacity()) samples_.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  ~Latency() {
    if (samples_.empty()) return;
    std::sort(samples_.begin(), samples_.end());
    state_.counters["median_us"] = samples_[samples_.size() / 2];
    state_.counters["p99_us"] = samples_[std::min(samples_.size() - 1, samples_.size() * 99 / 100)];
    state_.counters["max_us"] = samples_.back();
  }

 private:
  benchmark::State& state_;
  std::vector<double> samples_;
};

}  // namespace reflexplan::bench
