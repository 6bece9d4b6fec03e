// Forward kinematics must not allocate after construction: count global allocations around it.
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "reflexplan/collision/robot_model.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace reflexplan::collision;

TEST(ForwardKinematics, DoesNotAllocate) {
  for (const char* robot : {"arm6.urdf", "mobile_manipulator.urdf", "drone.urdf"}) {
    const RobotModel model = RobotModel::from_urdf_file(std::filesystem::path(REFLEXPLAN_SOURCE_DIR) / "scenarios/robots" / robot);
    std::vector<double> q(model.dof(), 0.3);
    std::vector<Eigen::Isometry3d> X(model.link_count());
    const long before = g_allocations.load();
    for (int i = 0; i < 1000; ++i) {
      q[0] = 0.001 * i;
      model.forward_kinematics(q, X);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << robot;
    EXPECT_TRUE(X.back().matrix().allFinite());
  }
}
