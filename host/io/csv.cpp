#include "io/csv.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "errors.h"
#include "io/input_file.h"
#include "io/output_file.h"

namespace hairvk {

int CsvTable::find(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

std::string trim(const std::string& s) {
  size_t begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  size_t end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

}  // namespace

CsvTable readCsv(const std::string& path, const CsvRowPlan& planRows) {
  std::string bytes = readInputFile(path, "the CSV file", kMaxCsvFileBytes);
  const uint64_t lines =
      uint64_t(std::count(bytes.begin(), bytes.end(), '\n')) + (bytes.empty() || bytes.back() == '\n' ? 0 : 1);
  std::istringstream in(std::move(bytes));
  CsvTable table;
  std::string line;
  size_t lineNumber = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    if (trim(line).empty()) continue;
    std::vector<std::string> fields = splitFields(line);
    if (table.columns.empty()) {
      for (const std::string& name : fields) {
        if (name.empty()) throw InputError(path + ":" + std::to_string(lineNumber) + ": empty column name in header");
        if (table.find(name) >= 0)
          throw InputError(path + ":" + std::to_string(lineNumber) + ": column '" + name + "' appears twice");
        table.columns.push_back(name);
      }
      if (planRows) planRows(lines - lineNumber, table.columns.size());
      continue;
    }
    if (fields.size() != table.columns.size())
      throw InputError(path + ":" + std::to_string(lineNumber) + ": " + std::to_string(fields.size()) +
                       " fields, but the header has " + std::to_string(table.columns.size()));
    std::vector<double> row(fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      const char* text = fields[i].c_str();
      char* end = nullptr;
      errno = 0;
      row[i] = std::strtod(text, &end);
      // A NUL inside the field would end strtod's string early.
      if (fields[i].empty() || end != text + fields[i].size())
        throw InputError(path + ":" + std::to_string(lineNumber) + ": column '" + table.columns[i] +
                         "': '" + fields[i] + "' is not a number");
    }
    table.rows.push_back(std::move(row));
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (table.columns.empty()) throw InputError(path + ": empty file (expected a header row)");
  return table;
}

void writeCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows, int significantDigits) {
  std::ostringstream out;
  for (size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << '\n';
  char buffer[64];
  for (const std::vector<double>& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      std::snprintf(buffer, sizeof buffer, "%.*g", significantDigits, row[i]);
      out << (i ? "," : "") << buffer;
    }
    out << '\n';
  }
  writeFileAtomically(path, out.str());
}

}  // namespace hairvk
