// `hairvk bench render` run as a subprocess (HAIRVK_BINARY) with
// HAIRVK_VALIDATION=1: bad flags are rejected with exit 2 and a message
// naming the flag, before any scene renders; --time-to-error renders its
// reference once into --reference-dir and reads it back after.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/cycles_peer.h"
#include "run_command.h"

namespace hairvk {
namespace {

using test::RunResult;

RunResult benchRender(const std::vector<std::string>& extra, const test::TemporaryDirectory& dir = {}) {
  std::vector<std::string> args = {"bench", "render", "--scenes", HAIRVK_SCENES_DIR};
  args.insert(args.end(), extra.begin(), extra.end());
  return test::runCommand(HAIRVK_BINARY, args, {{"HAIRVK_VALIDATION", "1"}}, dir);
}

TEST(BenchRenderCommand, BadResolutionExits2NamingTheFlag) {
  for (const char* value : {"64", "0x8", "8x0", "-8x8", "8x8x8", "20000x8", ""}) {
    const RunResult r = benchRender({"--res", value});
    EXPECT_EQ(r.status, 2) << "'" << value << "': " << r.err;
    EXPECT_NE(r.err.find("bench render: --res = '" + std::string(value) + "' is not WxH"), std::string::npos)
        << r.err;
  }
}

TEST(BenchRenderCommand, BadSppExits2NamingTheFlag) {
  for (const char* value : {"0", "-1", "2.5", "many"}) {
    const RunResult r = benchRender({"--spp", value});
    EXPECT_EQ(r.status, 2) << "'" << value << "': " << r.err;
    EXPECT_NE(r.err.find("bench render: --spp = '" + std::string(value) + "' is not an integer"), std::string::npos)
        << r.err;
  }
}

TEST(BenchRenderCommand, FlagWithoutValueExits2NamingTheFlag) {
  for (const char* flag : {"--res", "--spp", "--device", "--scene", "--scenes"}) {
    const RunResult r = benchRender({flag});
    EXPECT_EQ(r.status, 2) << flag << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("bench render: ") + flag + " needs a value"), std::string::npos) << r.err;
  }
}

TEST(BenchRenderCommand, UnknownFlagExits2NamingIt) {
  const RunResult r = benchRender({"--precision", "double"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bench render: unknown option '--precision'"), std::string::npos) << r.err;
}

TEST(BenchRenderCommand, MissingScenesDirectoryExits2NamingIt) {
  const RunResult r = benchRender({"--scenes", "/nonexistent/hairvk-scenes"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("scenes directory '/nonexistent/hairvk-scenes' does not exist"), std::string::npos) << r.err;
}

TEST(BenchRenderCommand, TimeToErrorFlagsWithoutTimeToErrorExit2) {
  for (const char* flag : {"--reference-spp", "--reference-dir", "--seeds", "--cycles", "--cycles-script"}) {
    const RunResult r = benchRender({flag, "4"});
    EXPECT_EQ(r.status, 2) << flag << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("bench render: ") + flag + " goes with --time-to-error"), std::string::npos)
        << r.err;
  }
}

TEST(BenchRenderCommand, ReferenceDirWithoutReferenceSppExits2) {
  const RunResult r = benchRender({"--time-to-error", "--reference-dir", "refs"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bench render: --reference-dir goes with --reference-spp"), std::string::npos) << r.err;
}

TEST(BenchRenderCommand, BadSeedsAndCyclesChoiceExit2NamingTheFlag) {
  const RunResult seeds = benchRender({"--time-to-error", "--seeds", "1"});
  EXPECT_EQ(seeds.status, 2) << seeds.err;
  EXPECT_NE(seeds.err.find("bench render: --seeds = '1'"), std::string::npos) << seeds.err;
  const RunResult cycles = benchRender({"--time-to-error", "--cycles", "/nonexistent/blender"});
  EXPECT_EQ(cycles.status, 2) << cycles.err;
  EXPECT_NE(cycles.err.find("--cycles = '/nonexistent/blender' is neither auto, off nor a Blender executable"),
            std::string::npos)
      << cycles.err;
}

TEST(BenchRenderCommand, BadReferenceSppExits2NamingTheFlag) {
  const RunResult r = benchRender({"--time-to-error", "--reference-spp", "1"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bench render: --reference-spp = '1' is not an integer"), std::string::npos) << r.err;
}

TEST(BenchRenderCommand, TimeToErrorRendersTheReferenceOnceAndReadsItBack) {
  const test::TemporaryDirectory dir;
  const std::string refs = (dir.path() / "refs").string();
  const std::vector<std::string> args = {"--time-to-error", "--scene", HAIRVK_SCENES_DIR "/furball.json", "--res",
                                         "8x8", "--spp", "1", "--seeds", "2", "--cycles", "off", "--reference-spp", "2",
                                         "--reference-dir", refs};
  const RunResult first = benchRender(args, dir);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_NE(first.err.find("furball: reference, CPU double, 2 spp"), std::string::npos) << first.err;
  EXPECT_NE(first.out.find("| furball        | gpu       |       8x8 |     1 |     2 |"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("| furball        | cpu-float |       8x8 |     1 |     2 |"), std::string::npos)
      << first.out;
  const RunResult second = benchRender(args, dir);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.err.find("furball: reference from " + refs + "/furball_8x8_2spp.exr"), std::string::npos)
      << second.err;
}

// Cycles rows beside hairvk's, from the same generated fur ball (written to
// a .hair file for Blender) with the same seeds.
TEST(BenchRenderCommand, TimeToErrorRendersCyclesBesideWhenBlenderIsInstalled) {
  if (!blenderOnPath()) GTEST_SKIP() << "blender is not on PATH (apt-get install blender)";
  const test::TemporaryDirectory dir;
  const RunResult r = benchRender({"--time-to-error", "--scene", HAIRVK_SCENES_DIR "/furball.json", "--res", "8x8",
                                   "--spp", "1", "--seeds", "2", "--cycles-script",
                                   HAIRVK_SOURCE_DIR "/tools/cycles_render.py"},
                                  dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("| furball        | cycles    |       8x8 |     1 |     2 |"), std::string::npos) << r.out;
  // hairvk's rows carry their ratios to the Cycles row.
  const size_t gpu = r.out.find("| furball        | gpu       |");
  ASSERT_NE(gpu, std::string::npos) << r.out;
  EXPECT_NE(r.out.substr(gpu, r.out.find('\n', gpu) - gpu).find("x |"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hairvk
