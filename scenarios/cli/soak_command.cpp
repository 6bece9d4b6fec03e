// `reflexplan otg-soak N`: random problems of the families with every option, on all
// cores, through every property check; failures are printed as JSON lines.
#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "reflexplan/scenarios/otg_property.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace reflexplan::cli {

int run_soak(const SoakArgs& args) {
  using namespace reflexplan::scenarios;
  std::vector<Family> families;
  if (args.family == "all") {
    families = {Family::ruckig, Family::book, Family::edge};
  } else {
    families = {*family_from_string(args.family)};
  }
  const unsigned threads = args.threads ? args.threads : std::max(1u, std::thread::hardware_concurrency());
  PropertyOptions options;
  options.check.dense_samples = 16;
  options.consistency_points = 1;
  options.strict_consistency = args.strict;
  const RandomOptions random_options = RandomOptions::all();

  std::atomic<std::uint64_t> next{0}, failures{0}, done{0};
  std::mutex output;
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::uint64_t i; (i = next.fetch_add(1)) < args.count;) {
      Random random(problem_seed(args.seed, i));
      const Family family = families[i % families.size()];
      const otg::Input input = random_problem(family, random, random_options);
      std::string failure;
      try {
        failure = check_problem(input, random, options);
      } catch (const std::exception& e) {
        failure = std::string("[exception] ") + e.what();
      }
      if (!failure.empty()) {
        const std::uint64_t f = failures.fetch_add(1);
        if (f < args.max_reported) {
          std::lock_guard lock(output);
          std::cout << failure_line(input, "seed " + std::to_string(args.seed) + " problem " + std::to_string(i) +
                                               " (" + std::string(to_string(family)) + "): " + failure)
                    << std::endl;
        }
      }
      done.fetch_add(1, std::memory_order_relaxed);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker);
  std::atomic<bool> stop{false};
  std::thread progress([&] {
    auto last = std::chrono::steady_clock::now();
    while (!stop.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      const auto now = std::chrono::steady_clock::now();
      if (now - last > std::chrono::seconds(30)) {
        last = now;
        std::lock_guard lock(output);
        std::cerr << "otg-soak: " << done.load() << " / " << args.count << " problems, " << failures.load()
                  << " failures\n";
      }
    }
  });
  for (auto& t : pool) t.join();
  stop = true;
  progress.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "otg-soak: " << args.count << " problems (family " << args.family << ", seed " << args.seed << ", "
            << threads << " threads) in " << seconds << " s: " << failures.load() << " failures\n";
  return failures.load() == 0 ? 0 : 1;
}

}  // namespace reflexplan::cli
