#pragma once

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "geom/layout.h"

namespace thrustspace::cli {

// Thruster ids joined with commas ("1,8").
inline std::string JoinIds(const std::vector<std::string>& ids) {
  std::string out;
  for (const std::string& id : ids) out += (out.empty() ? "" : ",") + id;
  return out;
}

// How a run's failures read in titles and text: ", failed {1,5}, stuck on {3}, degraded {4}"
// (each part only when it has ids; empty without failures).
inline std::string FailureSuffix(const std::vector<std::string>& off,
                                 const std::vector<std::string>& stuck_on = {},
                                 const std::vector<std::string>& degraded = {}) {
  std::string out;
  if (!off.empty()) out += ", failed {" + JoinIds(off) + "}";
  if (!stuck_on.empty()) out += ", stuck on {" + JoinIds(stuck_on) + "}";
  if (!degraded.empty()) out += ", degraded {" + JoinIds(degraded) + "}";
  return out;
}

inline nlohmann::json Rows(const Eigen::MatrixXd& matrix) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < matrix.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < matrix.cols(); ++c) row.push_back(matrix(r, c));
    rows.push_back(row);
  }
  return rows;
}

// Columns of a matrix as a list of points.
inline nlohmann::json Columns(const Eigen::MatrixXd& matrix) { return Rows(matrix.transpose()); }

inline nlohmann::json Vector(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

template <typename T>
nlohmann::json Optional(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

// A number, or null when it is not finite (JSON has no infinity).
inline nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The inverse of Finite: null as +inf (an unvisited size's least radius, no sizing yet).
inline double OrInfinity(const nlohmann::json& j) {
  return j.is_null() ? HUGE_VAL : j.get<double>();
}

// The inverse of Optional: j[key] as a T, or nothing when it is null.
template <typename T>
std::optional<T> OptionalField(const nlohmann::json& j, const char* key) {
  return j.at(key).is_null() ? std::nullopt : std::optional<T>(j.at(key).get<T>());
}

// Thruster indices as their ids.
inline nlohmann::json Ids(const geom::Layout& layout, std::span<const int> indices) {
  nlohmann::json out = nlohmann::json::array();
  for (int i : indices) out.push_back(layout.thrusters[i].id);
  return out;
}

inline std::string IdList(const geom::Layout& layout, std::span<const int> indices) {
  std::string out = "{";
  for (std::size_t k = 0; k < indices.size(); ++k) {
    out += (k ? "," : "") + layout.thrusters[indices[k]].id;
  }
  return out + "}";
}

// ", failed {1,8}, stuck on {3}" by layout indices (each part only when it has any): how a
// figure's title names its failures.
inline std::string FailureText(const geom::Layout& layout, std::span<const int> failed,
                               std::span<const int> stuck_on = {}) {
  std::string out;
  if (!failed.empty()) out += ", failed " + IdList(layout, failed);
  if (!stuck_on.empty()) out += ", stuck on " + IdList(layout, stuck_on);
  return out;
}

}  // namespace thrustspace::cli
