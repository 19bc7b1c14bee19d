// The hairvk command line and `hairvk bsdf`, run as a subprocess
// (HAIRVK_BINARY) with HAIRVK_VALIDATION=1, each test in a fresh temporary
// directory: good input against the C++ reference, bad input rejected with
// exit 2, a message naming the problem and no output written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "shading/bsdf_probe.h"
#include "run_command.h"
#include "math/shader_math.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using test::readFile;
using test::RunResult;
using test::writeFile;

const double kPi = 3.14159265358979323846;

std::string formatted(double value, int significantDigits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significantDigits, value);
  return buffer;
}

// A CSV of text fields.
struct CsvText {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  std::string text() const {
    std::string out;
    for (size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
    out += '\n';
    for (const auto& row : rows) {
      for (size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + row[i];
      out += '\n';
    }
    return out;
  }

  static CsvText parse(const std::string& text) {
    CsvText csv;
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      std::vector<std::string> fields;
      std::istringstream fieldStream(line);
      std::string field;
      while (std::getline(fieldStream, field, ',')) fields.push_back(field);
      if (csv.columns.empty())
        csv.columns = fields;
      else
        csv.rows.push_back(fields);
    }
    return csv;
  }

  const std::string& field(size_t row, const std::string& column) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == column) return rows[row].at(i);
    throw std::runtime_error("no column " + column);
  }
};

// The canonical columns and a good row, as text; bad-input tests change one field of a second copy.
const std::vector<std::string> kColumns = {"h",         "beta_m",    "beta_n",    "alpha_deg", "eta",
                                           "sigma_a_r", "sigma_a_g", "sigma_a_b", "wo_x",      "wo_y",
                                           "wo_z",      "wi_x",      "wi_y",      "wi_z"};
const std::vector<std::string> kGoodRow = {"0.3", "0.3", "0.3", "2", "1.55", "0.06", "0.1",
                                           "0.2", "0.5", "0.866", "0", "-0.4", "0.3", "0.8"};

CsvText goodCsvWith(const std::string& column, const std::string& text) {
  CsvText csv{kColumns, {kGoodRow, kGoodRow}};
  for (size_t i = 0; i < kColumns.size(); ++i)
    if (kColumns[i] == column) csv.rows[1][i] = text;
  return csv;
}

// Good rows for comparisons with the reference: moderate roughness (the
// GPU comparison needs values well away from float's limits), unnormalised
// directions, and edges of the valid range (h = -1, alpha = 10, eta = 3).
struct GoodQuery {
  double h, betaM, betaN, alphaDeg, eta;
  glm::dvec3 sigmaA, wo, wi;
};
const std::vector<GoodQuery> kGoodQueries = {
    {0.3, 0.3, 0.3, 2, 1.55, {0.06, 0.1, 0.2}, {0.5, 0.866, 0}, {-0.4, 0.3, 0.8}},
    {-0.7, 0.1, 0.5, -5, 1.3, {0.5, 1, 2}, {0.1, -0.5, 0.8}, {0.2, 0.9, -0.3}},
    {0.95, 0.8, 0.2, 10, 2.5, {0, 0, 0}, {0, 0, 2}, {0.3, 0.4, 0.5}},
    {-1, 1, 1, 0, 3, {3, 4, 5}, {-0.2, 0.1, 0.3}, {0.1, -0.3, 0.2}},
};
// The geometry columns in a scrambled order, the absorption columns mixed in.
const std::vector<std::string> kScrambledGeometry = {"wi_z", "eta",  "h",      "wo_x", "beta_n", "wi_x",
                                                     "alpha_deg", "wo_z", "beta_m", "wi_y", "wo_y"};

// A CSV of kGoodQueries in the scrambled order, with `absorption` (column
// names and each query's values) spliced in after the third column.
CsvText goodCsv(const std::vector<std::string>& absorptionColumns,
                const std::vector<std::vector<double>>& absorptionValues) {
  CsvText csv;
  csv.columns = kScrambledGeometry;
  csv.columns.insert(csv.columns.begin() + 3, absorptionColumns.begin(), absorptionColumns.end());
  for (size_t r = 0; r < kGoodQueries.size(); ++r) {
    const GoodQuery& q = kGoodQueries[r];
    std::vector<std::string> row;
    for (const std::string& c : csv.columns) {
      double value = c == "h" ? q.h : c == "beta_m" ? q.betaM : c == "beta_n" ? q.betaN : c == "alpha_deg" ? q.alphaDeg
                   : c == "eta" ? q.eta : c == "wo_x" ? q.wo.x : c == "wo_y" ? q.wo.y : c == "wo_z" ? q.wo.z
                   : c == "wi_x" ? q.wi.x : c == "wi_y" ? q.wi.y : c == "wi_z" ? q.wi.z : NAN;
      for (size_t k = 0; k < absorptionColumns.size(); ++k)
        if (c == absorptionColumns[k]) value = absorptionValues[r][k];
      row.push_back(formatted(value, 17));  // round-trips the double
    }
    csv.rows.push_back(row);
  }
  return csv;
}

CsvText goodSigmaACsv() {
  std::vector<std::vector<double>> values;
  for (const GoodQuery& q : kGoodQueries) values.push_back({q.sigmaA.x, q.sigmaA.y, q.sigmaA.z});
  return goodCsv({"sigma_a_r", "sigma_a_g", "sigma_a_b"}, values);
}

// What `hairvk bsdf` evaluates for q, per its documented conversions:
// alpha from degrees, directions normalised.
BsdfQuery referenceQuery(const GoodQuery& q, glm::dvec3 sigmaA) {
  BsdfQuery b;
  b.h = q.h;
  b.betaM = q.betaM;
  b.betaN = q.betaN;
  b.alpha = q.alphaDeg * (kPi / 180);
  b.eta = q.eta;
  b.sigmaA = sigmaA;
  b.wo = q.wo / glm::length(q.wo);
  b.wi = q.wi / glm::length(q.wi);
  return b;
}

std::vector<BsdfResult> referenceResults(Precision precision) {
  std::vector<BsdfQuery> queries;
  for (const GoodQuery& q : kGoodQueries) queries.push_back(referenceQuery(q, q.sigmaA));
  return probeBsdfCpu(queries, ProbeMode::Evaluate, precision);
}

const char* const kResultColumns[] = {"f_r", "f_g", "f_b", "pdf"};
double resultValue(const BsdfResult& r, int k) { return k < 3 ? r.f[k] : r.pdf; }

class CliTest : public ::testing::Test {
 protected:
  fs::path path(const std::string& name) const { return dir_.path() / name; }

  // Runs `program args...` with HAIRVK_VALIDATION=1 (see test::runCommand).
  RunResult run(const std::string& program, const std::vector<std::string>& args) const {
    return test::runCommand(program, args, {{"HAIRVK_VALIDATION", "1"}}, dir_);
  }
  RunResult hairvk(const std::vector<std::string>& args) const { return run(HAIRVK_BINARY, args); }

  // `hairvk bsdf --in in.csv --out out.csv [extra]` with `input` as in.csv.
  RunResult bsdf(const CsvText& input, const std::vector<std::string>& extra = {}) const {
    writeFile(path("in.csv"), input.text());
    std::vector<std::string> args = {"bsdf", "--in", path("in.csv").string(), "--out", path("out.csv").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return hairvk(args);
  }

  // Method: runs the kGoodQueries once with the absorption `columns` and
  // `values`, once with sigma_a_* = `sigmaA` (printed with 17 digits, so
  // the command reads exactly those doubles): f and pdf must be equal as text.
  void expectSameAsSigmaA(const std::vector<std::string>& columns, const std::vector<std::vector<double>>& values,
                          const std::vector<glm::dvec3>& sigmaA) const {
    std::vector<std::vector<double>> sigmaValues;
    for (glm::dvec3 s : sigmaA) sigmaValues.push_back({s.x, s.y, s.z});
    std::vector<CsvText> outputs;
    for (const CsvText& input : {goodCsv(columns, values), goodCsv({"sigma_a_r", "sigma_a_g", "sigma_a_b"}, sigmaValues)}) {
      RunResult r = bsdf(input);
      ASSERT_EQ(r.status, 0) << r.err;
      outputs.push_back(CsvText::parse(readFile(path("out.csv"))));
    }
    ASSERT_EQ(outputs[0].rows.size(), kGoodQueries.size());
    for (size_t row = 0; row < kGoodQueries.size(); ++row)
      for (const char* c : kResultColumns)
        EXPECT_EQ(outputs[0].field(row, c), outputs[1].field(row, c)) << "row " << row << " " << c;
  }

  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_.path())) names.insert(entry.path().filename().string());
    return names;
  }

  // Runs `hairvk args` twice, without out.csv and with a good out.csv in
  // place; each time it must exit 2 with every `expected` substring in
  // stderr and leave the directory as it was (no out.csv, no temporary, the
  // old out.csv byte-identical).
  void expectRejected(const std::vector<std::string>& args, const std::vector<std::string>& expected) const {
    const std::string previous = "h,f_r\n0.5,0.25\n";
    for (bool existing : {false, true}) {
      SCOPED_TRACE(existing ? "with a good out.csv in place" : "without out.csv");
      if (existing)
        writeFile(path("out.csv"), previous);
      else
        fs::remove(path("out.csv"));
      std::set<std::string> before = listing();
      RunResult r = hairvk(args);
      EXPECT_EQ(r.status, 2) << r.err;
      for (const std::string& text : expected) EXPECT_NE(r.err.find(text), std::string::npos) << "stderr: " << r.err << "expected: " << text;
      EXPECT_EQ(listing(), before);
      if (existing) {
        EXPECT_EQ(readFile(path("out.csv")), previous);
      }
    }
  }
  void expectRejected(const CsvText& input, const std::vector<std::string>& expected,
                      const std::vector<std::string>& extra = {}) const {
    writeFile(path("in.csv"), input.text());
    std::vector<std::string> args = {"bsdf", "--in", path("in.csv").string(), "--out", path("out.csv").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    expectRejected(args, expected);
  }

  test::TemporaryDirectory dir_;
};

using BsdfCommandTest = CliTest;
using BsdfCommandRejects = CliTest;

// Checks out.csv: the input columns and rows as printed with `digits`,
// then f_r, f_g, f_b, pdf equal (as text) to `expected` printed alike.
void expectOutput(const CsvText& input, const std::string& outText, const std::vector<BsdfResult>& expected,
                  int digits) {
  CsvText out = CsvText::parse(outText);
  std::vector<std::string> columns = input.columns;
  columns.insert(columns.end(), std::begin(kResultColumns), std::end(kResultColumns));
  ASSERT_EQ(out.columns, columns);
  ASSERT_EQ(out.rows.size(), input.rows.size());
  for (size_t r = 0; r < input.rows.size(); ++r) {
    for (const std::string& c : input.columns)
      EXPECT_EQ(out.field(r, c), formatted(std::stod(input.field(r, c)), digits)) << "row " << r << " " << c;
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(out.field(r, kResultColumns[k]), formatted(resultValue(expected[r], k), digits))
          << "row " << r << " " << kResultColumns[k];
  }
}

// Method: the 4 kGoodQueries, columns scrambled, on the CPU in float (the
// default): exit 0 and every field equal as text to probeBsdfCpu (float)
// printed with 9 significant digits.
TEST_F(BsdfCommandTest, ScrambledColumnsMatchTheFloatReferenceTo9Digits) {
  CsvText input = goodSigmaACsv();
  RunResult r = bsdf(input);
  ASSERT_EQ(r.status, 0) << r.err;
  expectOutput(input, readFile(path("out.csv")), referenceResults(Precision::Float), 9);
}

// Method: as above with --precision double: 17 digits, probeBsdfCpu (double).
TEST_F(BsdfCommandTest, DoublePrecisionMatchesTheDoubleReferenceTo17Digits) {
  CsvText input = goodSigmaACsv();
  RunResult r = bsdf(input, {"--precision", "double"});
  ASSERT_EQ(r.status, 0) << r.err;
  expectOutput(input, readFile(path("out.csv")), referenceResults(Precision::Double), 17);
}

// Method: the 4 kGoodQueries with --device gpu (validation on; exit 5
// would mean validation messages): f and pdf within 1e-4 relative of the
// double reference.
TEST_F(BsdfCommandTest, GpuDeviceAgreesWithTheCpuWithin1e4Relative) {
  RunResult r = bsdf(goodSigmaACsv(), {"--device", "gpu"});
  ASSERT_EQ(r.status, 0) << r.err;
  CsvText out = CsvText::parse(readFile(path("out.csv")));
  std::vector<BsdfResult> expected = referenceResults(Precision::Double);
  ASSERT_EQ(out.rows.size(), expected.size());
  for (size_t row = 0; row < expected.size(); ++row)
    for (int k = 0; k < 4; ++k) {
      double want = resultValue(expected[row], k);
      EXPECT_NEAR(std::stod(out.field(row, kResultColumns[k])), want, 1e-4 * std::abs(want))
          << "row " << row << " " << kResultColumns[k];
    }
}

TEST_F(BsdfCommandTest, MelaninColumnsEqualTheEquivalentSigmaA) {
  const std::vector<std::vector<double>> melanin = {{0.3, 0.1}, {1.2, 0}, {0, 0.8}, {8, 2}};
  std::vector<glm::dvec3> sigmaA;
  for (const auto& m : melanin) sigmaA.push_back(f64::sigmaAFromMelanin(m[0], m[1]));
  expectSameAsSigmaA({"eumelanin", "pheomelanin"}, melanin, sigmaA);
}

TEST_F(BsdfCommandTest, ColorColumnsEqualTheEquivalentSigmaA) {
  const std::vector<std::vector<double>> colors = {{0.8, 0.5, 0.2}, {1, 1, 1}, {0.05, 0.3, 0.9}, {0.01, 0.02, 0.03}};
  std::vector<glm::dvec3> sigmaA;
  for (size_t r = 0; r < colors.size(); ++r)
    sigmaA.push_back(
        f64::sigmaAFromReflectance(glm::dvec3(colors[r][0], colors[r][1], colors[r][2]), kGoodQueries[r].betaN));
  expectSameAsSigmaA({"color_r", "color_g", "color_b"}, colors, sigmaA);
}

// A header without rows is a valid, empty table: exit 0, a header-only output.
TEST_F(BsdfCommandTest, HeaderOnlyInputGivesHeaderOnlyOutput) {
  RunResult r = bsdf(CsvText{kColumns, {}});
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> outColumns = kColumns;
  outColumns.insert(outColumns.end(), std::begin(kResultColumns), std::end(kResultColumns));
  EXPECT_EQ(readFile(path("out.csv")), (CsvText{outColumns, {}}.text()));
}

// Bad input. Each test's rejected field is in the second data row, so the
// message must name "row 2" (or line 3 for CSV syntax).

TEST_F(BsdfCommandRejects, MissingInputFile) {
  expectRejected({"bsdf", "--in", path("nosuch.csv").string(), "--out", path("out.csv").string()},
                 {"nosuch.csv", "cannot open"});
}
TEST_F(BsdfCommandRejects, InputThatIsADirectory) {
  fs::create_directory(path("indir"));
  expectRejected({"bsdf", "--in", path("indir").string(), "--out", path("out.csv").string()},
                 {"indir", "is a directory"});
}
TEST_F(BsdfCommandRejects, EmptyFile) { expectRejected(CsvText{}, {"in.csv", "empty file"}); }
TEST_F(BsdfCommandRejects, RowWithTooFewFields) {
  CsvText csv = goodCsvWith("h", "0");
  csv.rows[1].pop_back();
  expectRejected(csv, {"in.csv:3", "13 fields, but the header has 14"});
}
TEST_F(BsdfCommandRejects, FieldThatIsNotANumber) {
  expectRejected(goodCsvWith("eta", "abc"), {"in.csv:3", "column 'eta'", "'abc' is not a number"});
}
TEST_F(BsdfCommandRejects, NanBetaM) { expectRejected(goodCsvWith("beta_m", "nan"), {"row 2", "beta_m = nan", "[0.01, 1]"}); }
TEST_F(BsdfCommandRejects, BetaMBelowRange) {
  expectRejected(goodCsvWith("beta_m", "0.005"), {"row 2", "beta_m = 0.005", "[0.01, 1]"});
}
TEST_F(BsdfCommandRejects, BetaNAboveRange) {
  expectRejected(goodCsvWith("beta_n", "1.5"), {"row 2", "beta_n = 1.5", "[0.01, 1]"});
}
TEST_F(BsdfCommandRejects, EtaOfOne) { expectRejected(goodCsvWith("eta", "1"), {"row 2", "eta = 1 ", "(1, 3]"}); }
TEST_F(BsdfCommandRejects, EtaAboveRange) { expectRejected(goodCsvWith("eta", "3.5"), {"row 2", "eta = 3.5", "(1, 3]"}); }
TEST_F(BsdfCommandRejects, AlphaAboveRange) {
  expectRejected(goodCsvWith("alpha_deg", "11"), {"row 2", "alpha_deg = 11", "[-10, 10]"});
}
TEST_F(BsdfCommandRejects, HAboveRange) { expectRejected(goodCsvWith("h", "1.5"), {"row 2", "h = 1.5", "[-1, 1]"}); }
TEST_F(BsdfCommandRejects, NegativeSigmaA) {
  expectRejected(goodCsvWith("sigma_a_g", "-0.1"), {"row 2", "sigma_a_g = -0.1", "[0, inf)"});
}
TEST_F(BsdfCommandRejects, InfiniteSigmaA) {
  expectRejected(goodCsvWith("sigma_a_b", "inf"), {"row 2", "sigma_a_b = inf", "[0, inf)"});
}

CsvText colorCsv(const std::string& green) {
  CsvText csv{{"h", "beta_m", "beta_n", "alpha_deg", "eta", "color_r", "color_g", "color_b", "wo_x", "wo_y", "wo_z",
               "wi_x", "wi_y", "wi_z"},
              {kGoodRow, kGoodRow}};
  csv.rows[0][5] = csv.rows[1][5] = "0.5";
  csv.rows[1][6] = green;
  return csv;
}
TEST_F(BsdfCommandRejects, ColorOfZero) { expectRejected(colorCsv("0"), {"row 2", "color_g = 0", "(0, 1]"}); }
TEST_F(BsdfCommandRejects, ColorAboveOne) { expectRejected(colorCsv("1.5"), {"row 2", "color_g = 1.5", "(0, 1]"}); }
TEST_F(BsdfCommandRejects, NegativeEumelanin) {
  CsvText csv{{"h", "beta_m", "beta_n", "alpha_deg", "eta", "eumelanin", "pheomelanin", "wo_x", "wo_y", "wo_z",
               "wi_x", "wi_y", "wi_z"},
              {}};
  std::vector<std::string> row = kGoodRow;
  row.erase(row.begin() + 7);
  csv.rows = {row, row};
  csv.rows[1][5] = "-0.5";
  expectRejected(csv, {"row 2", "eumelanin = -0.5", "[0, inf)"});
}
TEST_F(BsdfCommandRejects, TwoAbsorptionGroups) {
  CsvText csv = goodCsvWith("h", "0");
  csv.columns.insert(csv.columns.end(), {"eumelanin", "pheomelanin"});
  for (auto& row : csv.rows) row.insert(row.end(), {"0.5", "0.5"});
  expectRejected(csv, {"in.csv", "give one absorption"});
}
TEST_F(BsdfCommandRejects, MissingColumn) {
  CsvText csv = goodCsvWith("h", "0");
  csv.columns.erase(csv.columns.begin() + 4);
  for (auto& row : csv.rows) row.erase(row.begin() + 4);
  expectRejected(csv, {"in.csv", "missing column 'eta'"});
}
TEST_F(BsdfCommandRejects, UnknownColumn) {
  CsvText csv = goodCsvWith("h", "0");
  csv.columns.push_back("colour");
  for (auto& row : csv.rows) row.push_back("1");
  expectRejected(csv, {"in.csv", "unknown column 'colour'"});
}
TEST_F(BsdfCommandRejects, DuplicateColumn) {
  CsvText csv = goodCsvWith("h", "0");
  csv.columns.push_back("h");
  for (auto& row : csv.rows) row.push_back("0");
  expectRejected(csv, {"in.csv:1", "column 'h' appears twice"});
}
TEST_F(BsdfCommandRejects, ZeroDirection) {
  CsvText csv = goodCsvWith("wi_x", "0");
  csv.rows[1][12] = csv.rows[1][13] = "0";
  expectRejected(csv, {"row 2", "wi must be a finite, non-zero direction"});
}
TEST_F(BsdfCommandRejects, NanDirection) {
  expectRejected(goodCsvWith("wo_y", "nan"), {"row 2", "wo must be a finite, non-zero direction"});
}
TEST_F(BsdfCommandRejects, UnknownOption) {
  expectRejected(goodCsvWith("h", "0"), {"unknown option '--fast'"}, {"--fast"});
}
TEST_F(BsdfCommandRejects, DoublePrecisionOnTheGpu) {
  expectRejected(goodCsvWith("h", "0"), {"--precision double", "CPU only"}, {"--precision", "double", "--device", "gpu"});
}
TEST_F(BsdfCommandRejects, HalfPrecision) {
  expectRejected(goodCsvWith("h", "0"), {"--precision = 'half'", "double, float"}, {"--precision", "half"});
}
TEST_F(BsdfCommandRejects, MissingOut) {
  writeFile(path("in.csv"), goodCsvWith("h", "0").text());
  expectRejected({"bsdf", "--in", path("in.csv").string()}, {"--out is required"});
}
TEST_F(BsdfCommandRejects, OutInAMissingDirectory) {
  writeFile(path("in.csv"), goodCsvWith("h", "0").text());
  expectRejected({"bsdf", "--in", path("in.csv").string(), "--out", path("nodir/out.csv").string()},
                 {"nodir/out.csv", "the output directory does not exist"});
}

// The command line outside `bsdf`.

TEST_F(CliTest, HelpExitsZero) {
  RunResult r = hairvk({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: hairvk"), std::string::npos);
}
TEST_F(CliTest, NoCommandExitsTwoWithUsage) {
  RunResult r = hairvk({});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("usage: hairvk"), std::string::npos);
}
TEST_F(CliTest, UnknownCommandExitsTwo) {
  RunResult r = hairvk({"nosuchcommand"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown command 'nosuchcommand'"), std::string::npos) << r.err;
}
TEST_F(CliTest, DevicesListsLlvmpipe) {
  RunResult r = hairvk({"devices"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("llvmpipe"), std::string::npos) << r.out;
}
// A device index that does not exist is a Vulkan error (exit 3) whose
// message lists the devices there are; no output is written.
TEST_F(CliTest, UnknownDeviceIndexExitsThreeListingTheDevices) {
  writeFile(path("in.csv"), goodCsvWith("h", "0").text());
  RunResult r = hairvk({"bsdf", "--in", path("in.csv").string(), "--out", path("out.csv").string(), "--device", "99"});
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.err.find("no Vulkan device matches '99'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("llvmpipe"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("out.csv")));
}

// Smoke test of tools/plot_lobes.py (found from this file's path) at a
// coarse 24-step resolution: it runs `hairvk bsdf` and must write a PNG.
TEST_F(CliTest, PlotLobesToolWritesAPng) {
  const std::string python = "/usr/bin/python3";
  if (run(python, {"-c", "import matplotlib"}).status != 0) GTEST_SKIP() << python << " has no matplotlib";
  fs::path script = fs::path(HAIRVK_SOURCE_DIR) / "tools" / "plot_lobes.py";
  RunResult r = run(python, {script.string(), "--hairvk", HAIRVK_BINARY, "--out", path("lobes.png").string(),
                             "--resolution", "24"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(readFile(path("lobes.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

}  // namespace
}  // namespace hairvk
