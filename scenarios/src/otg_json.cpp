#include "reflexplan/scenarios/otg_json.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace reflexplan::scenarios {

namespace {

using nlohmann::json;

// Markers that stand in for the non-standard literals NaN / Infinity / -Infinity, which strict JSON
// parsers reject; they are turned back into numbers when an array entry is read.
constexpr const char* kNaNMarker = "@@reflexplan:NaN";
constexpr const char* kPosInfMarker = "@@reflexplan:Infinity";
constexpr const char* kNegInfMarker = "@@reflexplan:-Infinity";
constexpr std::size_t kMarkerPrefix = 13;  // "@@reflexplan:"

bool starts_with_word(std::string_view s, std::size_t at, std::string_view word) {
  if (s.size() - at < word.size()) return false;
  for (std::size_t k = 0; k < word.size(); ++k) {
    if (std::tolower(static_cast<unsigned char>(s[at + k])) != std::tolower(static_cast<unsigned char>(word[k])))
      return false;
  }
  const std::size_t end = at + word.size();
  return end == s.size() || !std::isalnum(static_cast<unsigned char>(s[end]));
}

// Replaces bare NaN / Infinity / -Infinity / inf / -inf tokens outside string literals by markers.
std::string replace_non_finite_literals(std::string_view in) {
  std::string out;
  out.reserve(in.size() + 16);
  bool in_string = false;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < in.size()) {
        out += in[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    const bool negative = c == '-';
    const std::size_t at = negative ? i + 1 : i;
    const char* marker = nullptr;
    std::size_t length = 0;
    if (!negative && starts_with_word(in, at, "nan")) {
      marker = kNaNMarker, length = 3;
    } else if (starts_with_word(in, at, "infinity")) {
      marker = negative ? kNegInfMarker : kPosInfMarker, length = 8;
    } else if (starts_with_word(in, at, "inf")) {
      marker = negative ? kNegInfMarker : kPosInfMarker, length = 3;
    } else if (c == '+' && starts_with_word(in, i + 1, "infinity")) {
      marker = kPosInfMarker, length = 9;
    }
    if (marker) {
      out += '"';
      out += marker;
      out += '"';
      i = at + length - 1;
      continue;
    }
    out += c;
  }
  return out;
}

std::string describe(const json& value) {
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    if (s.rfind("@@reflexplan:", 0) == 0) return s.substr(kMarkerPrefix);
    return "\"" + s + "\"";
  }
  std::string d = value.dump();
  if (d.size() > 40) d = d.substr(0, 37) + "...";
  return d;
}

// Reads a number (or a non-finite marker). Returns false when `value` is not a number.
bool read_number(const json& value, double& out) {
  if (value.is_number()) {
    out = value.get<double>();
    return true;
  }
  if (value.is_string()) {
    const std::string& s = value.get_ref<const std::string&>();
    if (s == kNaNMarker) return out = std::numeric_limits<double>::quiet_NaN(), true;
    if (s == kPosInfMarker) return out = std::numeric_limits<double>::infinity(), true;
    if (s == kNegInfMarker) return out = -std::numeric_limits<double>::infinity(), true;
  }
  return false;
}

struct Reader {
  const json& object;
  std::string error;

  bool fail(std::string message) {
    if (error.empty()) error = std::move(message);
    return false;
  }

  // Reads `key` as an array of numbers; `size` is the expected size (0: any, set to the size read).
  bool array(const char* key, std::vector<double>& out, std::size_t& size, bool required) {
    const auto it = object.find(key);
    if (it == object.end() || it->is_null()) {
      if (required) return fail(std::string(key) + " is missing (an array with one entry per DOF)");
      return true;
    }
    if (!it->is_array()) return fail(std::string(key) + " must be an array of numbers, got " + describe(*it));
    if (size != 0 && it->size() != size) {
      return fail(std::string(key) + " has " + std::to_string(it->size()) + " entries, current_position has " +
                  std::to_string(size));
    }
    out.assign(it->size(), 0.0);
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!read_number((*it)[i], out[i])) {
        return fail(std::string(key) + "[" + std::to_string(i) + "] must be a number, got " + describe((*it)[i]));
      }
      if (!std::isfinite(out[i])) {
        return fail(std::string(key) + "[" + std::to_string(i) + "] must be finite, got " + describe((*it)[i]));
      }
    }
    if (size == 0) size = out.size();
    return true;
  }

  bool flags(const char* key, std::vector<bool>& out, std::size_t size) {
    const auto it = object.find(key);
    if (it == object.end() || it->is_null()) return true;
    if (!it->is_array()) return fail(std::string(key) + " must be an array of booleans, got " + describe(*it));
    if (it->size() != size) {
      return fail(std::string(key) + " has " + std::to_string(it->size()) + " entries, current_position has " +
                  std::to_string(size));
    }
    out.assign(size, true);
    for (std::size_t i = 0; i < size; ++i) {
      const json& v = (*it)[i];
      if (v.is_boolean()) {
        out[i] = v.get<bool>();
      } else if (v.is_number_integer() && (v.get<long long>() == 0 || v.get<long long>() == 1)) {
        out[i] = v.get<long long>() == 1;
      } else {
        return fail(std::string(key) + "[" + std::to_string(i) + "] must be true or false, got " + describe(v));
      }
    }
    return true;
  }

  template <typename Enum, std::size_t N>
  bool enumeration(const char* key, Enum& out, const std::pair<const char*, Enum> (&values)[N]) {
    const auto it = object.find(key);
    if (it == object.end() || it->is_null()) return true;
    std::string expected;
    for (std::size_t k = 0; k < N; ++k) expected += std::string(k ? ", " : "") + "\"" + values[k].first + "\"";
    if (!it->is_string()) return fail(std::string(key) + " must be one of " + expected + ", got " + describe(*it));
    const std::string& s = it->get_ref<const std::string&>();
    for (const auto& [name, value] : values) {
      if (s == name) {
        out = value;
        return true;
      }
    }
    return fail(std::string(key) + ": unknown value " + describe(*it) + " (expected one of " + expected + ")");
  }

  bool scalar(const char* key, std::optional<double>& out) {
    const auto it = object.find(key);
    if (it == object.end() || it->is_null()) return true;
    double v = 0.0;
    if (!read_number(*it, v)) return fail(std::string(key) + " must be a number, got " + describe(*it));
    if (!std::isfinite(v) || v < 0) return fail(std::string(key) + " must be >= 0 and finite, got " + describe(*it));
    out = v;
    return true;
  }
};

constexpr std::pair<const char*, otg::Synchronization> kSynchronizations[] = {
    {"time", otg::Synchronization::time}, {"phase", otg::Synchronization::phase}, {"none", otg::Synchronization::none}};
constexpr std::pair<const char*, otg::ControlInterface> kInterfaces[] = {{"position", otg::ControlInterface::position},
                                                                         {"velocity", otg::ControlInterface::velocity}};

bool parse_object(std::string_view line, json& object, std::string& error) {
  object = json::parse(replace_non_finite_literals(line), nullptr, /*allow_exceptions=*/false);
  if (object.is_discarded()) {
    // Re-parse with exceptions for the position and reason of the first syntax error.
    try {
      const json again = json::parse(replace_non_finite_literals(line));
      (void)again;
      error = "unparsable JSON line";
    } catch (const json::exception& e) {
      std::string what = e.what();
      const auto colon = what.find("syntax error");
      error = "unparsable JSON line: " + (colon == std::string::npos ? what : what.substr(colon));
    }
    return false;
  }
  if (!object.is_object()) {
    error = "the line must be a JSON object, got " + describe(object);
    return false;
  }
  return true;
}

OtgParse finish(otg::Input input) {
  OtgParse r;
  r.error = otg::validate(input);
  r.ok = r.error.empty();
  r.input = std::move(input);
  return r;
}

}  // namespace

OtgParse parse_otg_input(std::string_view line) {
  json object;
  OtgParse r;
  if (!parse_object(line, object, r.error)) return r;
  Reader read{object, {}};
  otg::Input in;
  read.enumeration("synchronization", in.synchronization, kSynchronizations);
  read.enumeration("control_interface", in.control_interface, kInterfaces);
  std::size_t n = 0;
  read.array("current_position", in.current_position, n, true);
  if (!read.error.empty()) return r.error = read.error, r;
  if (n == 0) return r.error = "current_position must have at least one entry", r;
  in.current_velocity.assign(n, 0.0);
  in.current_acceleration.assign(n, 0.0);
  in.target_velocity.assign(n, 0.0);
  in.enabled.assign(n, true);
  const bool velocity = in.control_interface == otg::ControlInterface::velocity;
  if (velocity) in.target_position = in.current_position;
  read.array("current_velocity", in.current_velocity, n, false);
  read.array("current_acceleration", in.current_acceleration, n, false);
  read.array("target_position", in.target_position, n, !velocity);
  read.array("target_velocity", in.target_velocity, n, false);
  read.array("max_velocity", in.max_velocity, n, true);
  read.array("max_acceleration", in.max_acceleration, n, true);
  read.array("max_jerk", in.max_jerk, n, true);
  if (object.contains("min_velocity") && !object["min_velocity"].is_null()) {
    in.min_velocity.emplace();
    read.array("min_velocity", *in.min_velocity, n, false);
  }
  if (object.contains("min_acceleration") && !object["min_acceleration"].is_null()) {
    in.min_acceleration.emplace();
    read.array("min_acceleration", *in.min_acceleration, n, false);
  }
  read.flags("enabled", in.enabled, n);
  read.scalar("minimum_duration", in.minimum_duration);
  if (!read.error.empty()) return r.error = read.error, r;
  return finish(std::move(in));
}

OtgParse apply_otg_overrides(std::string_view line, const otg::Input& base) {
  json object;
  OtgParse r;
  if (!parse_object(line, object, r.error)) return r;
  Reader read{object, {}};
  otg::Input in = base;
  std::size_t n = base.dofs();
  read.enumeration("synchronization", in.synchronization, kSynchronizations);
  read.enumeration("control_interface", in.control_interface, kInterfaces);
  read.array("current_position", in.current_position, n, false);
  read.array("current_velocity", in.current_velocity, n, false);
  read.array("current_acceleration", in.current_acceleration, n, false);
  read.array("target_position", in.target_position, n, false);
  read.array("target_velocity", in.target_velocity, n, false);
  read.array("max_velocity", in.max_velocity, n, false);
  read.array("max_acceleration", in.max_acceleration, n, false);
  read.array("max_jerk", in.max_jerk, n, false);
  if (object.contains("min_velocity")) {
    if (object["min_velocity"].is_null()) {
      in.min_velocity.reset();
    } else {
      in.min_velocity.emplace();
      read.array("min_velocity", *in.min_velocity, n, false);
    }
  }
  if (object.contains("min_acceleration")) {
    if (object["min_acceleration"].is_null()) {
      in.min_acceleration.reset();
    } else {
      in.min_acceleration.emplace();
      read.array("min_acceleration", *in.min_acceleration, n, false);
    }
  }
  read.flags("enabled", in.enabled, n);
  if (object.contains("minimum_duration") && object["minimum_duration"].is_null()) in.minimum_duration.reset();
  read.scalar("minimum_duration", in.minimum_duration);
  if (!read.error.empty()) return r.error = read.error, r;
  return finish(std::move(in));
}

std::string otg_result_line(otg::Result result, const otg::Trajectory& trajectory, const std::string& error,
                            std::optional<double> calc_us) {
  json out = json::object();
  if (otg::is_error(result)) {
    out["result"] = otg::to_string(result);
    out["error"] = error;
  } else {
    out["result"] = "ok";
    out["duration"] = trajectory.duration;
    out["min_durations"] = trajectory.min_durations;
    json segments = json::array();
    for (const otg::Profile& p : trajectory.profiles) {
      json dof = json::array();
      double total = 0.0;
      for (std::size_t k = 0; k < p.count; ++k) {
        const double jerk = p.segments[k].jerk == 0.0 ? 0.0 : p.segments[k].jerk;  // no "-0.0"
        dof.push_back(json::array({p.segments[k].duration, jerk}));
        total += p.segments[k].duration;
      }
      // DOFs that finish early (synchronization "none") move on with zero jerk.
      if (trajectory.duration - total > 0.0) dof.push_back(json::array({trajectory.duration - total, 0.0}));
      segments.push_back(std::move(dof));
    }
    out["segments"] = std::move(segments);
  }
  if (calc_us) out["calc_us"] = *calc_us;
  return out.dump();
}

std::string otg_error_line(std::string_view code, std::string_view reason) {
  json out = json::object();
  out["result"] = code;
  out["error"] = reason;
  return out.dump();
}

namespace {

// Full-precision number text; non-finite values as the literals parse_otg_input accepts.
void put_number(std::ostringstream& os, double v) {
  if (std::isnan(v)) {
    os << "NaN";
  } else if (std::isinf(v)) {
    os << (v > 0 ? "Infinity" : "-Infinity");
  } else {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    os << buffer;
  }
}

void put_array(std::ostringstream& os, const char* key, const std::vector<double>& values) {
  os << ",\"" << key << "\":[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) os << ',';
    put_number(os, values[i]);
  }
  os << ']';
}

}  // namespace

std::string otg_input_line(const otg::Input& in) {
  std::ostringstream os;
  os << "{\"dofs\":" << in.dofs() << ",\"synchronization\":\"" << otg::to_string(in.synchronization)
     << "\",\"control_interface\":\"" << otg::to_string(in.control_interface) << '"';
  put_array(os, "current_position", in.current_position);
  put_array(os, "current_velocity", in.current_velocity);
  put_array(os, "current_acceleration", in.current_acceleration);
  put_array(os, "target_position", in.target_position);
  put_array(os, "target_velocity", in.target_velocity);
  put_array(os, "max_velocity", in.max_velocity);
  put_array(os, "max_acceleration", in.max_acceleration);
  put_array(os, "max_jerk", in.max_jerk);
  if (in.min_velocity) put_array(os, "min_velocity", *in.min_velocity);
  if (in.min_acceleration) put_array(os, "min_acceleration", *in.min_acceleration);
  bool all_enabled = true;
  for (bool e : in.enabled) all_enabled = all_enabled && e;
  if (!all_enabled) {
    os << ",\"enabled\":[";
    for (std::size_t i = 0; i < in.enabled.size(); ++i) os << (i ? "," : "") << (in.enabled[i] ? "true" : "false");
    os << ']';
  }
  if (in.minimum_duration) {
    os << ",\"minimum_duration\":";
    put_number(os, *in.minimum_duration);
  }
  os << '}';
  return os.str();
}

}  // namespace reflexplan::scenarios
