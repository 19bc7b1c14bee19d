// Minimal CSV tables of numbers: a header row naming the columns, then one
// row of numbers per record.
#pragma once

#include <string>
#include <vector>

namespace hairvk {

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  // Index of a column, or -1.
  int find(const std::string& name) const;
};

// Throws InputError naming the file, line and column for anything that is
// not a rectangular table of finite-or-not numbers (NaN/Inf parse, and are
// left for the caller to judge, so it can name the field).
CsvTable readCsv(const std::string& path);

// Writes to a temporary file beside `path` and renames it into place.
void writeCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows, int significantDigits);

}  // namespace hairvk
