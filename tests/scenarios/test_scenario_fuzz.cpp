// Cheap fuzzing of the scenario loader: random mutations of a valid scenario (characters deleted,
// inserted, replaced, duplicated; lines deleted, duplicated, swapped) must give either a valid
// scenario or a ScenarioError naming the file — never a crash, a hang or any other exception.
// Seed: REFLEXPLAN_TEST_SEED (printed); iterations: REFLEXPLAN_FUZZ_ITERATIONS (default 3000).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "reflexplan/scenarios/scenario.hpp"
#include "scenario_text.hpp"
#include "support/seed.hpp"

namespace {

using namespace reflexplan;
using namespace reflexplan::test;

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    lines.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin + 1));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return lines;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l;
  return s;
}

// YAML's structural characters, digits, letters and the spellings of special values.
const std::string kAlphabet = ":-[]{},#&*!|>'\"%@` \t\n0123456789.eE+abcxyzpi_/\\~";
const std::vector<std::string> kTokens = {".nan", ".inf", "-",   "null", "~",  "pi",     "1e308",     "-0",   "[]",
                                          "{}",   "*a",   "&a ", "<<: ", "? ", "!!str ", "\"\\x00\"", "1e-9", "0"};

std::string mutate(std::string text, std::mt19937_64& rng) {
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const std::size_t mutations = 1 + pick(3);
  for (std::size_t m = 0; m < mutations; ++m) {
    if (text.empty()) text = "x";
    switch (pick(9)) {
      case 0:  // delete a character
        text.erase(pick(text.size()), 1);
        break;
      case 1:  // insert a character
        text.insert(pick(text.size() + 1), 1, kAlphabet[pick(kAlphabet.size())]);
        break;
      case 2:  // replace a character
        text[pick(text.size())] = kAlphabet[pick(kAlphabet.size())];
        break;
      case 3: {  // duplicate a run of characters
        const std::size_t at = pick(text.size());
        text.insert(at, text.substr(at, 1 + pick(12)));
        break;
      }
      case 4:  // insert a token
        text.insert(pick(text.size() + 1), kTokens[pick(kTokens.size())]);
        break;
      case 5: {  // delete a line
        auto lines = lines_of(text);
        if (!lines.empty()) lines.erase(lines.begin() + static_cast<long>(pick(lines.size())));
        text = joined(lines);
        break;
      }
      case 6: {  // duplicate a line
        auto lines = lines_of(text);
        if (!lines.empty()) {
          const std::size_t i = pick(lines.size());
          lines.insert(lines.begin() + static_cast<long>(pick(lines.size() + 1)), lines[i]);
        }
        text = joined(lines);
        break;
      }
      case 7: {  // swap two lines
        auto lines = lines_of(text);
        if (lines.size() > 1) std::swap(lines[pick(lines.size())], lines[pick(lines.size())]);
        text = joined(lines);
        break;
      }
      default: {  // change a digit (keeps the text plausible, reaches the value checks)
        std::vector<std::size_t> digits;
        for (std::size_t i = 0; i < text.size(); ++i)
          if (text[i] >= '0' && text[i] <= '9') digits.push_back(i);
        if (!digits.empty()) text[digits[pick(digits.size())]] = static_cast<char>('0' + pick(10));
        break;
      }
    }
  }
  return text;
}

TEST(ScenarioFuzz, MutatedFilesGiveAScenarioOrAScenarioError) {
  const std::uint64_t seed = test_seed(20261214);
  const std::uint64_t iterations = env_or("REFLEXPLAN_FUZZ_ITERATIONS", 3000);
  std::printf("scenario fuzz: REFLEXPLAN_TEST_SEED=%llu, %llu iterations\n", static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(iterations));
  std::mt19937_64 rng(seed);
  std::size_t valid = 0, errors = 0;
  for (std::uint64_t i = 0; i < iterations; ++i) {
    const std::string text = mutate(kValidScenario, rng);
    try {
      const scenarios::Scenario s = scenarios::parse_scenario(text, kVirtualFile);
      ++valid;
      // A scenario that loads is consistent with its robot.
      ASSERT_TRUE(s.robot.model) << "iteration " << i << ":\n" << text;
      ASSERT_EQ(s.start.position.size(), s.model().dof()) << "iteration " << i << ":\n" << text;
      ASSERT_EQ(s.goal.size(), s.model().dof()) << "iteration " << i << ":\n" << text;
      ASSERT_TRUE(s.start.velocity.empty() || s.start.velocity.size() == s.model().dof());
      ASSERT_TRUE(s.planner.bounds.empty() || s.planner.bounds.size() == s.model().dof());
      ASSERT_GT(s.world.padding, 0.0);
    } catch (const scenarios::ScenarioError& e) {
      ++errors;
      ASSERT_FALSE(e.problem().empty()) << "iteration " << i << ":\n" << text;
      ASSERT_NE(std::string(e.what()).find(e.file()), std::string::npos);
      ASSERT_FALSE(e.file().empty());
    } catch (const std::exception& e) {
      FAIL() << "iteration " << i << " (REFLEXPLAN_TEST_SEED=" << seed << "): unexpected exception: " << e.what()
             << "\n--- text ---\n"
             << text;
    } catch (...) {
      FAIL() << "iteration " << i << " (REFLEXPLAN_TEST_SEED=" << seed << "): unexpected non-standard exception"
             << "\n--- text ---\n"
             << text;
    }
  }
  std::printf("scenario fuzz: %zu valid, %zu errors\n", valid, errors);
  // Both outcomes occur: the mutations reach the validation, not only the YAML parser.
  EXPECT_GT(valid, iterations / 50);
  EXPECT_GT(errors, iterations / 2);
}

}  // namespace
