#pragma once
// Strict readers for optional JSON fields shared by the file parsers: a present field of the
// wrong type, size or a non-finite value is an error naming the field's path.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace dss::host::json_fields {

// Reads an optional finite number. False (with `error`) when present but not a finite number.
inline bool number(const nlohmann::json& obj, const char* key, const std::string& path,
                   std::optional<double>& out, std::string& error) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  if (!it->is_number()) {
    error = path + key + " must be a number";
    return false;
  }
  const double v = it->get<double>();
  if (!std::isfinite(v)) {
    error = path + key + " must be finite";
    return false;
  }
  out = v;
  return true;
}

// Same, writing into `out` only when present.
inline bool number_into(const nlohmann::json& obj, const char* key, const std::string& path,
                        double& out, std::string& error) {
  std::optional<double> v;
  if (!number(obj, key, path, v, error)) return false;
  if (v) out = *v;
  return true;
}

// A present array of exactly n finite numbers.
inline bool number_array(const nlohmann::json& obj, const char* key, const std::string& path,
                         std::size_t n, double* out, bool& present, std::string& error) {
  present = false;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  if (!it->is_array() || it->size() != n) {
    error = path + key + " must be an array of " + std::to_string(n) + " numbers";
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto& e = (*it)[i];
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      error = path + key + "[" + std::to_string(i) + "] must be a finite number";
      return false;
    }
    out[i] = e.get<double>();
  }
  present = true;
  return true;
}

// An optional object; false when present but not an object.
inline bool object(const nlohmann::json& obj, const char* key, const std::string& path,
                   const nlohmann::json*& out, std::string& error) {
  out = nullptr;
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  if (!it->is_object()) {
    error = path + key + " must be an object";
    return false;
  }
  out = &*it;
  return true;
}

// An optional integer in [lo, hi].
inline bool integer(const nlohmann::json& obj, const char* key, const std::string& path,
                    std::int64_t lo, std::int64_t hi, std::optional<std::int64_t>& out,
                    std::string& error) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return true;
  bool ok = it->is_number_integer() || it->is_number_unsigned();
  std::int64_t v = 0;
  if (ok) {
    if (it->is_number_unsigned() && it->get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) {
      ok = false;
    } else {
      v = it->get<std::int64_t>();
    }
  } else if (it->is_number_float()) {
    const double d = it->get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15) {
      ok = true;
      v = static_cast<std::int64_t>(d);
    }
  }
  if (!ok || v < lo || v > hi) {
    error = path + key + " must be an integer in [" + std::to_string(lo) + ", " +
            std::to_string(hi) + "]";
    return false;
  }
  out = v;
  return true;
}

}  // namespace dss::host::json_fields
