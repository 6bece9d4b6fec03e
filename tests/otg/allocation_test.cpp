// Real-time discipline: Generator::update allocates nothing after its first call, for 16 DOFs,
// across recalculations (new targets, new limits, other synchronization and interface, Variant B
// states) and on invalid input. The global operator new/delete are replaced in this executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

#include "reflexplan/otg/generator.hpp"
#include "reflexplan/scenarios/otg_random.hpp"

namespace {
std::atomic<long long> g_allocations{0};
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace {

using namespace reflexplan;
constexpr std::size_t kDofs = 16;

// A 16-DOF problem of the ruckig distribution; `directional` gives it min_velocity/min_acceleration.
otg::Input problem(scenarios::Random& r, bool directional) {
  scenarios::RandomOptions o;
  o.dofs = kDofs;
  o.p_directional = directional ? 1.0 : 0.0;
  return scenarios::random_problem(scenarios::Family::ruckig, r, o);
}

// Counts the allocations inside update() only.
long long counted_update(otg::Generator& gen, const otg::Input& in, otg::Output& out, otg::Result& result) {
  const long long before = g_allocations.load();
  result = gen.update(in, out);
  return g_allocations.load() - before;
}

void run_cycles(bool directional) {
  scenarios::Random r(scenarios::problem_seed(7, directional));
  otg::Input in = problem(r, directional);
  otg::Generator gen(kDofs, 0.001);
  otg::Output out(kDofs);
  otg::Result result;
  counted_update(gen, in, out, result);  // the first call may allocate
  ASSERT_FALSE(otg::is_error(result)) << out.error;
  out.pass_to_input(in);

  long long allocations = 0, recalculations = 0;
  for (int cycle = 1; cycle < 6000; ++cycle) {
    // Every 250 cycles something changes, so update recalculates from the current state.
    if (cycle % 250 == 0) {
      const otg::Input next = problem(r, directional);
      const int what = (cycle / 250) % 6;
      for (std::size_t i = 0; i < kDofs; ++i) {
        if (what == 0 || what == 3) in.target_position[i] = next.target_position[i];
        if (what == 0)
          in.target_velocity[i] = std::clamp(next.target_velocity[i], in.min_velocity_of(i), in.max_velocity[i]);
        if (what == 1) {  // tighter limits: Variant B from the current state
          in.max_velocity[i] *= 0.5, in.max_acceleration[i] *= 0.5, in.max_jerk[i] *= 0.8;
          if (in.min_velocity) (*in.min_velocity)[i] *= 0.5;
          if (in.min_acceleration) (*in.min_acceleration)[i] *= 0.5;
          in.target_velocity[i] = std::clamp(in.target_velocity[i], in.min_velocity_of(i), in.max_velocity[i]);
        }
        if (what == 2) in.max_velocity[i] *= 2, in.max_acceleration[i] *= 2;
        if (what == 5) in.enabled[i] = (i % 3) != 0;
      }
      if (what == 3) in.synchronization = otg::Synchronization::phase;
      if (what == 4)
        in.synchronization = otg::Synchronization::none, in.control_interface = otg::ControlInterface::velocity;
      if (what == 5)
        in.synchronization = otg::Synchronization::time, in.control_interface = otg::ControlInterface::position;
    }
    allocations += counted_update(gen, in, out, result);
    ASSERT_FALSE(otg::is_error(result)) << "cycle " << cycle << ": " << out.error;
    recalculations += out.new_calculation;
    out.pass_to_input(in);
  }
  EXPECT_GE(recalculations, 20);
  EXPECT_EQ(allocations, 0) << "Generator::update allocated after its first call";
}

TEST(OtgAllocation, UpdateAllocatesNothingAfterTheFirstCall) {
  run_cycles(false);
}

TEST(OtgAllocation, UpdateAllocatesNothingWithDirectionalLimits) {
  run_cycles(true);
}

// Invalid input in the per-cycle path: an error code and reason, no allocation, no exception.
TEST(OtgAllocation, InvalidInputAllocatesNothing) {
  scenarios::Random r(11);
  otg::Input in = problem(r, false);
  otg::Generator gen(kDofs, 0.001);
  otg::Output out(kDofs);
  otg::Result result;
  counted_update(gen, in, out, result);
  ASSERT_FALSE(otg::is_error(result));
  out.pass_to_input(in);
  otg::Input bad = in;
  bad.max_jerk[5] = 0.0;
  EXPECT_EQ(counted_update(gen, bad, out, result), 0);
  EXPECT_TRUE(otg::is_error(result));
  EXPECT_STRNE(out.error, "");
  bad = in;
  bad.current_velocity[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(counted_update(gen, bad, out, result), 0);
  EXPECT_TRUE(otg::is_error(result));
  // And it recovers with a valid input.
  EXPECT_EQ(counted_update(gen, in, out, result), 0);
  EXPECT_FALSE(otg::is_error(result)) << out.error;
}

}  // namespace
