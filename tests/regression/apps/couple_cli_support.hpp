#pragma once
// What the `rotormdo couple` regression tests share: the tiny UH-60A-like grid, generated once
// per test binary and folder name, and CSV outputs (history.csv, grid_history.csv) read back as
// numbers under their header.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "unit/apps/cli_runner.hpp"

namespace rmdo::test {

/// The tiny preset of cases/uh60a/rotor.toml written under fresh_dir(folder) (~10 s).
inline std::filesystem::path generate_tiny_uh60a_grid(const std::string& folder) {
  const auto dir = fresh_dir(folder);
  const auto r = run_rotormdo("grid rotor " + std::string(RMDO_SOURCE_DIR) +
                              "/cases/uh60a/rotor.toml --preset tiny --no-vtu --output " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "uh60a.lb8.ugrid";
}

/// A CSV file of numbers: its header and rows.
struct NumericCsv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& col) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == col) return rows.at(row).at(c);
    ADD_FAILURE() << "no column " << col;
    return std::nan("");
  }
};

inline NumericCsv read_numeric_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  NumericCsv t;
  std::string line;
  std::getline(in, line);
  for (std::stringstream ss(line); std::getline(ss, line, ',');) t.columns.push_back(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

}  // namespace rmdo::test
