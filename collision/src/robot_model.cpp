#include "reflexplan/collision/robot_model.hpp"

#include <cassert>
#include <cmath>
#include <set>

#include <yaml-cpp/yaml.h>

namespace reflexplan::collision {

std::optional<std::size_t> RobotModel::dof_index(const std::string& joint_name) const {
  for (std::size_t i = 0; i < dof_names_.size(); ++i)
    if (dof_names_[i] == joint_name) return i;
  return std::nullopt;
}

std::optional<std::size_t> RobotModel::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == link_name) return i;
  return std::nullopt;
}

void RobotModel::set_limits(std::vector<JointLimits> limits) {
  if (limits.size() != dof())
    throw std::invalid_argument("set_limits: got " + std::to_string(limits.size()) + " limits for " +
                                std::to_string(dof()) + " joints");
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const JointLimits& l = limits[i];
    const auto finite_pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!(l.lower <= l.upper) || !finite_pos(l.velocity) || !finite_pos(l.acceleration) || !finite_pos(l.jerk))
      throw std::invalid_argument("set_limits: joint '" + dof_names_[i] +
                                  "' needs lower <= upper and finite velocity, acceleration, "
                                  "jerk > 0");
  }
  limits_ = std::move(limits);
  compute_motion_bounds();  // prismatic travel enters the bounds
}

void RobotModel::apply_limits_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const auto fail = [&](const std::string& msg) -> void {
    throw RobotModelError("limits file '" + file + "': " + msg);
  };
  if (!std::filesystem::exists(path)) fail("file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    fail(std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) fail("top level must be a mapping with 'joints' (and optional 'defaults')");
  const auto read_value = [&](const YAML::Node& n, const std::string& where, const std::string& key) {
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(where + " key '" + key + "' is not a number");
    }
    if (!std::isfinite(v) || v <= 0.0) fail(where + " key '" + key + "' must be finite and > 0");
    return v;
  };
  struct Entry {
    std::optional<double> velocity, acceleration, jerk;
  };
  const auto read_entry = [&](const YAML::Node& n, const std::string& where) {
    if (!n.IsMap()) fail(where + " must be a mapping of velocity/acceleration/jerk");
    Entry e;
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (key == "velocity")
        e.velocity = read_value(kv.second, where, key);
      else if (key == "acceleration")
        e.acceleration = read_value(kv.second, where, key);
      else if (key == "jerk")
        e.jerk = read_value(kv.second, where, key);
      else
        fail(where + " has unknown key '" + key + "' (expected velocity, acceleration, jerk)");
    }
    return e;
  };
  Entry defaults;
  std::map<std::string, Entry> per_joint;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "robot") continue;
    if (key == "defaults") {
      defaults = read_entry(kv.second, "'defaults'");
    } else if (key == "joints") {
      if (!kv.second.IsMap()) fail("'joints' must be a mapping from joint name to limits");
      for (const auto& j : kv.second) {
        const std::string name = j.first.as<std::string>();
        if (!dof_index(name)) fail("joint '" + name + "' is not an actuated joint of robot '" + name_ + "'");
        per_joint[name] = read_entry(j.second, "joint '" + name + "'");
      }
    } else {
      fail("unknown top-level key '" + key + "' (expected robot, defaults, joints)");
    }
  }
  std::vector<JointLimits> limits = limits_;
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const Entry* e = per_joint.count(dof_names_[i]) ? &per_joint[dof_names_[i]] : nullptr;
    JointLimits& l = limits[i];
    if (e && e->velocity)
      l.velocity = *e->velocity;
    else if (!velocity_from_urdf_[i] && defaults.velocity)
      l.velocity = *defaults.velocity;
    if (e && e->acceleration)
      l.acceleration = *e->acceleration;
    else if (defaults.acceleration)
      l.acceleration = *defaults.acceleration;
    else
      l.acceleration = defaults_.acceleration_per_velocity * l.velocity;
    if (e && e->jerk)
      l.jerk = *e->jerk;
    else if (defaults.jerk)
      l.jerk = *defaults.jerk;
    else
      l.jerk = defaults_.jerk_per_acceleration * l.acceleration;
  }
  set_limits(std::move(limits));
}

namespace {

// X.linear() ← X.linear()·R(±e_k, angle) for a revolute joint about a coordinate axis: only two
// columns change, 12 multiplications instead of building the rotation and a full product.
void rotate_about(Eigen::Isometry3d& X, int k, double sign, double angle) {
  // About e_k: e_a -> c·e_a + s·e_b, e_b -> -s·e_a + c·e_b, with (k, a, b) cyclic.
  const double c = std::cos(angle), s = sign * std::sin(angle);
  static constexpr int kNext[5] = {0, 1, 2, 0, 1};
  const int a = kNext[k + 1], b = kNext[k + 2];
  const Eigen::Vector3d La = X.linear().col(a), Lb = X.linear().col(b);
  X.linear().col(a) = c * La + s * Lb;
  X.linear().col(b) = c * Lb - s * La;
}

}  // namespace

void RobotModel::prepare_kinematics() {
  joint_kinematics_.assign(joints_.size(), {});
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    JointKinematics& k = joint_kinematics_[i];
    k.translation_only = j.X_PJ.linear() == Eigen::Matrix3d::Identity();
    if (j.type == JointType::kRevolute || j.type == JointType::kContinuous)
      for (int a = 0; a < 3; ++a)
        if ((j.axis[a] == 1.0 || j.axis[a] == -1.0) && j.axis.squaredNorm() == 1.0) k.axis_index = a;
  }
}

void RobotModel::forward_kinematics(std::span<const double> q, std::span<Eigen::Isometry3d> X_WL) const {
  assert(q.size() == dof());
  assert(X_WL.size() == links_.size());
  X_WL[0].setIdentity();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    const JointKinematics& k = joint_kinematics_[i];
    const Eigen::Isometry3d& X_WP = X_WL[static_cast<std::size_t>(j.parent_link)];
    Eigen::Isometry3d& X_WC = X_WL[static_cast<std::size_t>(j.child_link)];
    if (k.translation_only) {
      // X_WP·X_PJ without the product by an identity rotation (same values; zeros may differ in
      // sign, which no later comparison, absolute value or sum with a non-zero term can see).
      X_WC.linear() = X_WP.linear();
      X_WC.translation() = X_WP.linear() * j.X_PJ.translation() + X_WP.translation();
      X_WC.makeAffine();
    } else {
      X_WC = X_WP * j.X_PJ;
    }
    if (j.type == JointType::kFixed) continue;
    const double value = j.dof >= 0 ? q[static_cast<std::size_t>(j.dof)]
                                    : j.mimic_multiplier * q[static_cast<std::size_t>(j.mimic_dof)] + j.mimic_offset;
    if (j.type == JointType::kPrismatic) {
      X_WC.translation() += X_WC.linear() * (value * j.axis);
    } else if (k.axis_index >= 0) {
      rotate_about(X_WC, k.axis_index, j.axis[k.axis_index], value);
    } else {
      X_WC.linear() = X_WC.linear() * Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
    }
  }
}

std::vector<Eigen::Isometry3d> RobotModel::forward_kinematics(std::span<const double> q) const {
  if (q.size() != dof())
    throw std::invalid_argument("forward_kinematics: q has " + std::to_string(q.size()) + " values, robot '" + name_ +
                                "' has " + std::to_string(dof()) + " actuated joints");
  std::vector<Eigen::Isometry3d> X(links_.size(), Eigen::Isometry3d::Identity());
  forward_kinematics(q, X);
  return X;
}

void RobotModel::compute_motion_bounds() {
  const std::size_t n = dof();
  motion_bound_.assign(links_.size() * n, 0.0);
  for (std::size_t l = 0; l < links_.size(); ++l) {
    double reach = 0.0;
    for (const CollisionElement& c : links_[l].collisions) reach = std::max(reach, c.reach);
    if (links_[l].collisions.empty()) continue;
    // Walk up the chain, accumulating the largest possible distance from each joint's origin to
    // any point of link l: offsets of the joints below it plus prismatic travel below it.
    double below = reach;  // distance bound from the current joint's frame origin
    for (int ji = links_[l].parent_joint; ji >= 0;) {
      const Joint& j = joints_[static_cast<std::size_t>(ji)];
      double coefficient = 0.0;
      double travel = 0.0;
      if (j.type == JointType::kPrismatic) {
        coefficient = 1.0;
        const int d = j.dof >= 0 ? j.dof : j.mimic_dof;
        const JointLimits& lim = limits_[static_cast<std::size_t>(d)];
        const double m = j.dof >= 0 ? 1.0 : std::abs(j.mimic_multiplier);
        const double off = j.dof >= 0 ? 0.0 : std::abs(j.mimic_offset);
        travel = m * std::max(std::abs(lim.lower), std::abs(lim.upper)) + off;
      } else if (j.type != JointType::kFixed) {
        coefficient = below;
      }
      if (j.dof >= 0)
        motion_bound_[l * n + static_cast<std::size_t>(j.dof)] += coefficient;
      else if (j.mimic_dof >= 0)
        motion_bound_[l * n + static_cast<std::size_t>(j.mimic_dof)] += std::abs(j.mimic_multiplier) * coefficient;
      below += j.X_PJ.translation().norm() + travel;
      ji = links_[static_cast<std::size_t>(j.parent_link)].parent_joint;
    }
  }
}

double RobotModel::max_displacement(std::span<const double> q_a, std::span<const double> q_b) const {
  const std::size_t n = dof();
  double worst = 0.0;
  for (std::size_t l = 0; l < links_.size(); ++l) {
    double s = 0.0;
    for (std::size_t j = 0; j < n; ++j) s += motion_bound_[l * n + j] * std::abs(q_b[j] - q_a[j]);
    worst = std::max(worst, s);
  }
  return worst;
}

bool RobotModel::adjacent(std::size_t a, std::size_t b) const {
  const auto parent_of = [&](std::size_t l) -> long {
    const int j = links_[l].parent_joint;
    return j < 0 ? -1 : joints_[static_cast<std::size_t>(j)].parent_link;
  };
  return parent_of(a) == static_cast<long>(b) || parent_of(b) == static_cast<long>(a);
}

}  // namespace reflexplan::collision
