#pragma once
// Reads the named-matrix fixtures written by tests/fixtures/generate/matrices.py.

#include <Eigen/Core>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

namespace seek::testing {

inline std::string fixture_path(const std::string& relative) {
  return std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/" + relative;
}

inline std::map<std::string, Eigen::MatrixXd> read_matrix_fixture(const std::string& relative) {
  const std::string path = fixture_path(relative);
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open fixture " + path);
  std::map<std::string, Eigen::MatrixXd> out;
  std::string name;
  Eigen::Index rows = 0, cols = 0;
  while (in >> name >> rows >> cols) {
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r) {
      for (Eigen::Index c = 0; c < cols; ++c) in >> m(r, c);
    }
    if (!in) throw std::runtime_error("malformed fixture " + path + " at " + name);
    out[name] = std::move(m);
  }
  return out;
}

}  // namespace seek::testing
