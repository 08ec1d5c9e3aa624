#pragma once

#include <Eigen/Core>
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

}  // namespace thrustspace::cli
