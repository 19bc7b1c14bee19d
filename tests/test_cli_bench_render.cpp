// `hairvk bench render` run as a subprocess (HAIRVK_BINARY) with
// HAIRVK_VALIDATION=1: bad flags are rejected with exit 2 and a message
// naming the flag, before any scene renders.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run_command.h"

namespace hairvk {
namespace {

using test::RunResult;

RunResult benchRender(const std::vector<std::string>& extra) {
  const test::TemporaryDirectory dir;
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

}  // namespace
}  // namespace hairvk
