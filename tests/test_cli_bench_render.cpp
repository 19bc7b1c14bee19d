// `hairvk bench render` run as a subprocess (HAIRVK_BINARY) with
// HAIRVK_VALIDATION=1: bad flags are rejected with exit 2 and a message
// naming the flag, before any scene renders; --time-to-error renders its
// reference once into --reference-dir and reads it back after.
#include <gtest/gtest.h>

#include <string>
#include <vector>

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

TEST(BenchRenderCommand, ReferenceFlagsWithoutTimeToErrorExit2) {
  for (const char* flag : {"--reference-spp", "--reference-dir"}) {
    const RunResult r = benchRender({flag, "4"});
    EXPECT_EQ(r.status, 2) << flag << ": " << r.err;
    EXPECT_NE(r.err.find("--reference-spp and --reference-dir go with --time-to-error"), std::string::npos) << r.err;
  }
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
                                         "8x8", "--spp", "1", "--reference-spp", "2", "--reference-dir", refs};
  const RunResult first = benchRender(args, dir);
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_NE(first.err.find("furball: reference, CPU double, 2 spp"), std::string::npos) << first.err;
  EXPECT_NE(first.out.find("| furball        | gpu       |     1 |"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("| furball        | cpu-float |     1 |"), std::string::npos) << first.out;
  const RunResult second = benchRender(args, dir);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.err.find("furball: reference from " + refs + "/furball_8x8_2spp.exr"), std::string::npos)
      << second.err;
}

}  // namespace
}  // namespace hairvk
