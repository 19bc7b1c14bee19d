// `hairvk bench trace` run as a subprocess (HAIRVK_BINARY) with
// HAIRVK_VALIDATION=1: the cubic flattening flags, --tree and --model-arrays reach the run
// and its table, and bad values are rejected with exit 2 and a message naming the
// flag. Runs use a tiny generated model; the default models take minutes.
#include <gtest/gtest.h>

#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "run_command.h"

namespace hairvk {
namespace {

using test::RunResult;

RunResult benchTrace(const std::vector<std::string>& extra) {
  const test::TemporaryDirectory dir;
  std::vector<std::string> args = {"bench", "trace", "straight", "--strands", "4", "--segments", "2",
                                   "--curve", "catmull-rom"};
  args.insert(args.end(), extra.begin(), extra.end());
  return test::runCommand(HAIRVK_BINARY, args, {{"HAIRVK_VALIDATION", "1"}}, dir);
}

TEST(BenchTraceCommand, CubicFlatteningFlagsAppearInTheTableHeader) {
  const RunResult r = benchTrace({"--cubic-depth", "3", "--cubic-tolerance", "0.25"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(--cubic-depth 3, --cubic-tolerance 0.25)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" yes |"), std::string::npos) << "device and CPU trees differ:\n" << r.out;
}

TEST(BenchTraceCommand, DefaultCubicFlatteningIsDepth5Tolerance1Over16) {
  const RunResult r = benchTrace({});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(--cubic-depth 5, --cubic-tolerance 0.0625)"), std::string::npos) << r.out;
}

// --tree sah traces through the binned-SAH tree (uploaded in place of the
// device's LBVH nodes: validation stays quiet) and says so; --stats prints
// both trees' SAH costs and the traversal profile of both ray kinds.
TEST(BenchTraceCommand, SahTreeRunsAndIsNamed) {
  const RunResult r = benchTrace({"--tree", "sah", "--stats"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("tree: sah (--tree)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", catmull-rom: LBVH "), std::string::npos) << r.out;
  const std::regex profile(R"(, (linear|catmull-rom), (camera|bounce): [0-9.]+ nodes, [0-9.]+ primitives, lane use [01]\.[0-9]+; )"
                           R"([0-9.]+ -> [0-9.]+ Mray/s regrouped \([0-9.]+x\))");
  EXPECT_EQ(std::distance(std::sregex_iterator(r.out.begin(), r.out.end(), profile), std::sregex_iterator()), 2)
      << r.out;
  const RunResult bad = benchTrace({"--tree", "binned"});
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--tree"), std::string::npos) << bad.err;
}

// --tree split, the default, traces through the renderers' LBVH over split
// references, built on the device as on the CPU (the same tree; validation
// stays quiet), and says so; --stats adds its SAH cost. --tree lbvh traces
// the LBVH without them and says so.
TEST(BenchTraceCommand, SplitTreeRunsAndIsNamed) {
  const RunResult r = benchTrace({"--stats"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("tree: split (--tree split|lbvh|sah), the renderer's"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", split LBVH "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" yes |"), std::string::npos) << "device and CPU trees differ:\n" << r.out;
  const RunResult unsplit = benchTrace({"--tree", "lbvh"});
  ASSERT_EQ(unsplit.status, 0) << unsplit.err;
  EXPECT_NE(unsplit.out.find("tree: lbvh (--tree): the LBVH without split references"), std::string::npos)
      << unsplit.out;
  EXPECT_NE(unsplit.out.find(" yes |"), std::string::npos) << "device and CPU trees differ:\n" << unsplit.out;
}

// --model-arrays picks the kernel build that reads nodes and points
// (shaders/kernels/model_arrays.glsl) and the table's footer names it; auto, for a
// model this small, binds them; validation stays quiet either way.
TEST(BenchTraceCommand, ModelArraysChoiceRunsAndIsNamed) {
  for (const auto& [value, named] : {std::pair{"address", "model arrays read by address"},
                                     std::pair{"bound", "model arrays bound"}, std::pair{"auto", "model arrays bound"}}) {
    const RunResult r = benchTrace({"--model-arrays", value});
    ASSERT_EQ(r.status, 0) << value << ": " << r.err;
    EXPECT_NE(r.out.find(std::string(", catmull-rom: ") + named + " (--model-arrays"), std::string::npos)
        << value << ":\n" << r.out;
  }
  const RunResult bad = benchTrace({"--model-arrays", "descriptors"});
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--model-arrays"), std::string::npos) << bad.err;
}

// --model-reads picks the traversal build that reads nodes as texels or
// from storage buffers (shaders/model_arrays.glsl MODEL_WORD_ARRAY); auto,
// on lavapipe (a CPU device), takes texels; texels by address is refused.
TEST(BenchTraceCommand, ModelReadsChoiceRunsAndIsNamed) {
  for (const auto& [value, named] : {std::pair{"texel", "nodes read as texels"},
                                     std::pair{"storage", "nodes read as storage buffers"},
                                     std::pair{"auto", "nodes read as texels"}}) {
    const RunResult r = benchTrace({"--model-reads", value, "--curve", "linear"});
    ASSERT_EQ(r.status, 0) << value << ": " << r.err;
    EXPECT_NE(r.out.find(std::string(named) + " (--model-reads"), std::string::npos) << value << ":\n" << r.out;
  }
  const RunResult byAddress = benchTrace({"--model-reads", "auto", "--model-arrays", "address", "--curve", "linear"});
  ASSERT_EQ(byAddress.status, 0) << byAddress.err;
  EXPECT_NE(byAddress.out.find("nodes read as storage buffers (--model-reads"), std::string::npos) << byAddress.out;
  const RunResult both = benchTrace({"--model-reads", "texel", "--model-arrays", "address"});
  EXPECT_EQ(both.status, 2) << both.err;
  EXPECT_NE(both.err.find("--model-reads texel"), std::string::npos) << both.err;
  const RunResult bad = benchTrace({"--model-reads", "uniform"});
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--model-reads"), std::string::npos) << bad.err;
}

TEST(BenchTraceCommand, BadCubicDepthExits2NamingTheFlag) {
  for (const char* value : {"0", "11", "-1", "2.5", "deep", ""}) {
    const RunResult r = benchTrace({"--cubic-depth", value});
    EXPECT_EQ(r.status, 2) << "'" << value << "': " << r.err;
    EXPECT_NE(r.err.find("--cubic-depth = '" + std::string(value) + "' is not an integer in [1, 10]"),
              std::string::npos)
        << r.err;
  }
}

TEST(BenchTraceCommand, BadCubicToleranceExits2NamingTheFlag) {
  for (const char* value : {"0", "-0.5", "inf", "nan", "0.1x", " 0.1", ""}) {
    const RunResult r = benchTrace({"--cubic-tolerance", value});
    EXPECT_EQ(r.status, 2) << "'" << value << "': " << r.err;
    EXPECT_NE(r.err.find("--cubic-tolerance = '" + std::string(value) + "' is not a number greater than 0"),
              std::string::npos)
        << r.err;
  }
}

TEST(BenchTraceCommand, CubicFlagWithoutValueExits2NamingTheFlag) {
  const RunResult r = benchTrace({"--cubic-tolerance"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--cubic-tolerance needs a value"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hairvk
