// Minimal CSV tables of numbers: a header row naming the columns, then one
// row of numbers per record.
#pragma once

#include <cstdint>
#include <functional>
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
// left for the caller to judge, so it can name the field). `planRows`,
// when given, is called once the header is read, before any row is parsed,
// with the lines after the header (the most rows the file holds) and the
// header's column count: where a caller plans its memory and throws to
// refuse.
// The most text writeCsv writes for a number, its comma included
// ("-1.2345678901234567e-308,").
constexpr uint64_t kCsvNumberBytes = 25;
using CsvRowPlan = std::function<void(uint64_t rows, size_t columns)>;
CsvTable readCsv(const std::string& path, const CsvRowPlan& planRows = {});

// Writes to a temporary file beside `path` and renames it into place.
void writeCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows, int significantDigits);

}  // namespace hairvk
