// hairvk bsdf: evaluates the hair BSDF for each row of a CSV file.
#include <cmath>
#include <cstdio>
#include <optional>

#include "shading/bsdf_probe.h"
#include "cmd/commands.h"
#include "io/csv.h"
#include "io/scene.h"
#include "errors.h"
#include "io/output_file.h"
#include "shading/hair_params.h"
#include "vk/context.h"

namespace hairvk {

namespace {

const std::vector<std::string> kGeometryColumns = {"h", "beta_m", "beta_n", "alpha_deg", "eta", "wo_x",
                                                   "wo_y", "wo_z", "wi_x", "wi_y", "wi_z"};

struct AbsorptionColumns {
  AbsorptionSource source;
  std::vector<std::string> names;
};
const std::vector<AbsorptionColumns> kAbsorptionColumns = {
    {AbsorptionSource::SigmaA, {"sigma_a_r", "sigma_a_g", "sigma_a_b"}},
    {AbsorptionSource::Melanin, {"eumelanin", "pheomelanin"}},
    {AbsorptionSource::Color, {"color_r", "color_g", "color_b"}},
};

glm::dvec3 unitDirection(const CsvTable& table, const std::vector<double>& row, const std::string& prefix,
                         const std::string& where) {
  glm::dvec3 w(row[table.find(prefix + "_x")], row[table.find(prefix + "_y")], row[table.find(prefix + "_z")]);
  double length = glm::length(w);
  if (!std::isfinite(length) || length == 0)
    throw InputError(where + ": " + prefix + " must be a finite, non-zero direction");
  return w / length;
}

std::vector<BsdfQuery> queriesFromTable(const CsvTable& table, const std::string& path) {
  for (const std::string& name : kGeometryColumns)
    if (table.find(name) < 0) throw InputError(path + ": missing column '" + name + "'");
  const AbsorptionColumns* absorption = nullptr;
  for (const AbsorptionColumns& group : kAbsorptionColumns) {
    bool any = false;
    for (const std::string& name : group.names) any |= table.find(name) >= 0;
    if (!any) continue;
    for (const std::string& name : group.names)
      if (table.find(name) < 0) throw InputError(path + ": missing column '" + name + "'");
    if (absorption)
      throw InputError(path + ": give one absorption: sigma_a_*, eumelanin/pheomelanin or color_*, not several");
    absorption = &group;
  }
  if (!absorption)
    throw InputError(path + ": missing absorption columns (sigma_a_r,g,b or eumelanin,pheomelanin or color_r,g,b)");
  for (const std::string& column : table.columns) {
    bool known = false;
    for (const std::string& name : kGeometryColumns) known |= name == column;
    for (const std::string& name : absorption->names) known |= name == column;
    if (!known) throw InputError(path + ": unknown column '" + column + "'");
  }

  std::vector<BsdfQuery> queries;
  queries.reserve(table.rows.size());
  for (size_t i = 0; i < table.rows.size(); ++i) {
    const std::vector<double>& row = table.rows[i];
    std::string where = path + ": row " + std::to_string(i + 1);
    auto column = [&](const std::string& name) { return row[table.find(name)]; };
    HairParamInput params;
    params.h = column("h");
    params.betaM = column("beta_m");
    params.betaN = column("beta_n");
    params.alphaDeg = column("alpha_deg");
    params.eta = column("eta");
    glm::dvec3 values(0);
    for (size_t k = 0; k < absorption->names.size(); ++k) values[int(k)] = column(absorption->names[k]);
    params.sigmaA = sigmaAFromSource(absorption->source, values, params.betaN, where);
    checkHairParams(params, where);

    BsdfQuery q;
    q.h = params.h;
    q.betaM = params.betaM;
    q.betaN = params.betaN;
    q.alpha = params.alphaDeg * (3.14159265358979323846 / 180);
    q.eta = params.eta;
    q.sigmaA = params.sigmaA;
    q.wo = unitDirection(table, row, "wo", where);
    q.wi = unitDirection(table, row, "wi", where);
    queries.push_back(q);
  }
  return queries;
}

}  // namespace

int runCommand(const BsdfArgs& args) {
  const std::string& inPath = args.input;
  const std::string& outPath = args.output;
  checkOutput(outPath, {inPath});
  // Each row is held as read and as written (its numbers and their text),
  // with its query and result, before any is parsed: a 1 GiB file of the
  // shortest rows would hold tens of GB.
  const uint64_t limit = args.maxHostMemoryBytes.value_or(kDefaultHostMemoryLimit);
  CsvTable table = readCsv(inPath, [&](uint64_t rows, size_t columns) {
    const uint64_t outColumns = columns + 4;
    const uint64_t perRow = kBsdfProbeHostBytesPerQuery + 3 * sizeof(std::vector<double>) + 8 * (columns + outColumns) +
                            2 * 16 + 2 * kCsvNumberBytes * outColumns;
    if (rows > limit / perRow)
      throw InputError(inPath + ": " + std::to_string(rows) + " lines of rows plan " + vk::formatBytes(rows * perRow) +
                       " of host memory (" + std::to_string(perRow) + " bytes a row), more than the limit of " +
                       vk::formatBytes(limit) + "; at most " + std::to_string(limit / perRow) + " rows (" +
                       kHostMemoryLimitRemedy + ")");
  });
  std::vector<BsdfQuery> queries = queriesFromTable(table, inPath);

  std::vector<BsdfResult> results;
  std::optional<vk::Context> context;
  if (args.device.cpu) {
    results = probeBsdfCpu(queries, ProbeMode::Evaluate, args.precision);
  } else {
    vk::ContextOptions contextOptions;
    contextOptions.deviceSelector = args.device.vulkanSelector;
    context.emplace(contextOptions);
    results = probeBsdfGpu(*context, queries, ProbeMode::Evaluate);
  }

  std::vector<std::string> columns = table.columns;
  for (const char* name : {"f_r", "f_g", "f_b", "pdf"}) columns.push_back(name);
  std::vector<std::vector<double>> rows = table.rows;
  for (size_t i = 0; i < rows.size(); ++i) {
    const BsdfResult& r = results[i];
    rows[i].insert(rows[i].end(), {r.f.x, r.f.y, r.f.z, r.pdf});
  }
  // Validation messages make the run a failure, which must not replace a good output.
  const int status = context ? exitStatusAfterValidation(*context, 0) : 0;
  if (status != 0) return status;
  writeCsv(outPath, columns, rows, args.precision == Precision::Double ? 17 : 9);
  std::fprintf(stderr, "bsdf: wrote %s (%zu %s)\n", outPath.c_str(), rows.size(), rows.size() == 1 ? "row" : "rows");
  return 0;
}

}  // namespace hairvk
