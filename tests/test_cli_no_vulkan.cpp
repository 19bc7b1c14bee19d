// The hairvk binary on a machine without the Vulkan loader, simulated with
// HAIRVK_VULKAN_LOADER naming a library that does not exist: hairvk must
// start, run what needs no Vulkan, and exit 3 naming the loader and the
// Debian package where Vulkan is needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "run_command.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;
using test::RunResult;

const std::string kMissingLoader = "/nonexistent/libvulkan.so.1";

const std::string kQueryHeader =
    "h,beta_m,beta_n,alpha_deg,eta,sigma_a_r,sigma_a_g,sigma_a_b,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z";
const std::string kQueryRow = "0.3,0.3,0.3,2,1.55,0.5,0.5,0.5,0.3,0.5,0.8,-0.2,0.1,0.9";

class NoVulkanLoaderTest : public ::testing::Test {
 protected:
  NoVulkanLoaderTest() { test::writeFile(path("in.csv"), kQueryHeader + "\n" + kQueryRow + "\n"); }

  fs::path path(const std::string& name) const { return dir_.path() / name; }

  RunResult hairvk(const std::vector<std::string>& args) const {
    return test::runCommand(HAIRVK_BINARY, args, {{"HAIRVK_VULKAN_LOADER", kMissingLoader}}, dir_);
  }
  RunResult bsdf(const std::string& device) const {
    return hairvk({"bsdf", "--in", path("in.csv").string(), "--out", path("out.csv").string(),
                   "--device", device});
  }

  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_.path())) {
      names.insert(entry.path().filename().string());
    }
    return names;
  }

  test::TemporaryDirectory dir_;
};

void expectMissingLoaderReported(const RunResult& r) {
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("cannot load the Vulkan loader (" + kMissingLoader + ": "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("install the Debian package libvulkan1"), std::string::npos) << r.err;
}

TEST_F(NoVulkanLoaderTest, DevicesExitsThreeNamingTheLoaderAndPackage) {
  expectMissingLoaderReported(hairvk({"devices"}));
}

TEST_F(NoVulkanLoaderTest, CpuBsdfRuns) {
  const RunResult r = bsdf("cpu");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string out = test::readFile(path("out.csv"));
  EXPECT_EQ(out.substr(0, out.find('\n')), kQueryHeader + ",f_r,f_g,f_b,pdf") << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;
}

TEST_F(NoVulkanLoaderTest, GpuBsdfExitsThreeWritingNothing) {
  expectMissingLoaderReported(bsdf("gpu"));
  EXPECT_EQ(listing(), std::set<std::string>{"in.csv"});
}

}  // namespace
}  // namespace hairvk
