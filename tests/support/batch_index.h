#pragma once
// A batch folder's index.csv as the tests read it: its rows (the header left out), each split into
// its cells.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pipescan/io/labels/csv_line.h"

namespace pipescan::test {

inline std::vector<std::vector<std::string>> index_rows(const std::filesystem::path& out) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(out / "index.csv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) rows.push_back(pipescan::io::split_csv_line(line));
  return rows;
}

}  // namespace pipescan::test
