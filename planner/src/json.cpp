#include "reflexplan/planner/json.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

namespace reflexplan::planner {
namespace {

using nlohmann::json;

json plan_json(const Plan& p) {
  json ms = json::array();
  for (const Milestone& m : p.milestones) ms.push_back({{"position", m.position}, {"velocity", m.velocity}});
  json legs = json::array();
  for (otg::Synchronization s : p.leg_synchronizations) legs.push_back(otg::to_string(s));
  json out = {
      {"joint_names", p.joint_names},
      {"start",
       {{"position", p.start.position}, {"velocity", p.start.velocity}, {"acceleration", p.start.acceleration}}},
      {"milestones", ms},
      {"limits", {{"velocity", p.max_velocity}, {"acceleration", p.max_acceleration}, {"jerk", p.max_jerk}}},
      {"synchronization", otg::to_string(p.synchronization)},
      {"leg_durations_s", p.leg_durations},
      {"executed_duration_s", p.executed_duration},
      {"path_length", p.path_length},
      {"planning_time_s", p.planning_time},
      {"simplification_time_s", p.simplification_time},
      {"parameterization_time_s", p.parameterization_time},
      {"shrunk_milestones", p.shrunk_milestones},
      {"lazy_retries", p.lazy_retries},
      {"otg_calculations", p.otg_calculations},
      {"planner", p.planner},
      {"seed", p.seed},
  };
  if (!p.leg_synchronizations.empty()) out["leg_synchronizations"] = legs;
  return out;
}

otg::Synchronization synchronization_from(const std::string& sync, const std::string& key) {
  if (sync == "time") return otg::Synchronization::time;
  if (sync == "phase") return otg::Synchronization::phase;
  if (sync == "none") return otg::Synchronization::none;
  throw std::invalid_argument("plan JSON: '" + key + "' must be time, phase or none, got '" + sync + "'");
}

const json& need(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw std::invalid_argument("plan JSON: missing key '" + where + key + "'");
  return j.at(key);
}

template <typename T>
T get(const json& j, const char* key, const std::string& where) {
  try {
    return need(j, key, where).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("plan JSON: key '" + where + key + "' has the wrong type: " + e.what());
  }
}

}  // namespace

std::string plan_to_json(const Plan& plan, int indent) { return plan_json(plan).dump(indent); }

std::string plan_to_json(const PlanOutcome& outcome, int indent) {
  json j;
  j["ok"] = outcome.ok();
  if (outcome.ok()) {
    j["plan"] = plan_json(outcome.plan);
  } else {
    j["error"] = to_string(outcome.error);
    j["message"] = outcome.message;
  }
  return j.dump(indent);
}

Plan plan_from_json(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("plan JSON: not valid JSON: ") + e.what());
  }
  Plan p;
  p.joint_names = get<std::vector<std::string>>(j, "joint_names", "");
  const json& s = need(j, "start", "");
  p.start.position = get<std::vector<double>>(s, "position", "start.");
  p.start.velocity = get<std::vector<double>>(s, "velocity", "start.");
  p.start.acceleration = get<std::vector<double>>(s, "acceleration", "start.");
  const json& ms = need(j, "milestones", "");
  if (!ms.is_array()) throw std::invalid_argument("plan JSON: 'milestones' must be an array");
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const std::string where = "milestones[" + std::to_string(i) + "].";
    p.milestones.push_back({get<std::vector<double>>(ms[i], "position", where), get<std::vector<double>>(ms[i], "velocity", where)});
  }
  const json& l = need(j, "limits", "");
  p.max_velocity = get<std::vector<double>>(l, "velocity", "limits.");
  p.max_acceleration = get<std::vector<double>>(l, "acceleration", "limits.");
  p.max_jerk = get<std::vector<double>>(l, "jerk", "limits.");
  p.synchronization = synchronization_from(get<std::string>(j, "synchronization", ""), "synchronization");
  if (j.contains("leg_synchronizations")) {
    const auto legs = get<std::vector<std::string>>(j, "leg_synchronizations", "");
    for (std::size_t h = 0; h < legs.size(); ++h)
      p.leg_synchronizations.push_back(synchronization_from(legs[h], "leg_synchronizations[" + std::to_string(h) + "]"));
  }
  p.leg_durations = get<std::vector<double>>(j, "leg_durations_s", "");
  p.executed_duration = get<double>(j, "executed_duration_s", "");
  p.path_length = get<double>(j, "path_length", "");
  p.planning_time = get<double>(j, "planning_time_s", "");
  p.simplification_time = get<double>(j, "simplification_time_s", "");
  p.parameterization_time = get<double>(j, "parameterization_time_s", "");
  p.shrunk_milestones = get<std::size_t>(j, "shrunk_milestones", "");
  if (j.contains("lazy_retries")) p.lazy_retries = get<std::size_t>(j, "lazy_retries", "");
  p.otg_calculations = get<std::size_t>(j, "otg_calculations", "");
  p.planner = get<std::string>(j, "planner", "");
  p.seed = get<std::uint32_t>(j, "seed", "");
  const std::size_t n = p.joint_names.size();
  auto check = [&](const std::vector<double>& v, const std::string& what) {
    if (v.size() != n) throw std::invalid_argument("plan JSON: '" + what + "' must have " + std::to_string(n) + " values");
  };
  check(p.start.position, "start.position");
  check(p.start.velocity, "start.velocity");
  check(p.start.acceleration, "start.acceleration");
  for (std::size_t i = 0; i < p.milestones.size(); ++i) {
    check(p.milestones[i].position, "milestones[" + std::to_string(i) + "].position");
    check(p.milestones[i].velocity, "milestones[" + std::to_string(i) + "].velocity");
  }
  check(p.max_velocity, "limits.velocity");
  check(p.max_acceleration, "limits.acceleration");
  check(p.max_jerk, "limits.jerk");
  if (!p.leg_synchronizations.empty() && p.leg_synchronizations.size() + 1 != p.milestones.size())
    throw std::invalid_argument("plan JSON: 'leg_synchronizations' must have one entry per leg (" +
                                std::to_string(p.milestones.empty() ? 0 : p.milestones.size() - 1) + ")");
  return p;
}

}  // namespace reflexplan::planner
