// Inputs that once crashed a loader or escaped it as something other than an
// InputError (found by the fuzz targets in tests/fuzz/ or by
// tests/test_bad_input.cpp): each now fails cleanly, naming the file and the
// problem. The files are in tests/fuzz/regressions/.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "errors.h"
#include "io/hair_file.h"
#include "io/image_io.h"
#include "io/obj_file.h"
#include "io/scene.h"
#include "../run_command.h"

namespace hairvk {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = HAIRVK_FUZZ_REGRESSIONS_DIR;

struct LoaderCase {
  const char* name;
  std::function<void(const std::string& path)> load;
  // The input: a file in kRegressions, or empty for a directory.
  const char* file;
  const char* problem;  // what the message says after naming the file
};

const LoaderCase kCases[] = {
    // fuzz_hair_file: the strand table was sized by the header's strand
    // count before any check, so 1.7e9 strands of a 208-byte file asked for
    // 6.7 GB.
    {"hair_strand_count_over_point_count", [](const std::string& p) { loadHairFile(p); },
     "hair/strand_count_over_point_count.hair", "1677721600 strands but 5 points: every strand has at least one point"},
    // fuzz_scene: nlohmann::json reports a number beyond double's range as
    // out_of_range, not parse_error, and it escaped as an internal error.
    {"scene_number_overflow", [](const std::string& p) { loadScene(p); }, "scene/number_overflow.json",
     "malformed JSON: [json.exception.out_of_range.406] number overflow parsing '92e869'"},
    // fuzz_exr (a 10 s timeout): OpenEXR allocates a string attribute at its
    // declared size before reading it, here 1.7 GB from a 488-byte file.
    {"exr_attribute_larger_than_the_file", [](const std::string& p) { readExr(p); }, "exr/string_attribute_2gib.exr",
     "cannot read the EXR file: attribute \"scene\" declares 1761607689 bytes, the file has 169 left"},
    // The same file as `hairvk info` reads it.
    {"exr_attribute_larger_than_the_file_info", [](const std::string& p) { summarizeExr(p); },
     "exr/string_attribute_2gib.exr",
     "cannot read the EXR file: attribute \"scene\" declares 1761607689 bytes, the file has 169 left"},
    // fuzz_exr (a timeout): OpenEXR reads a channel list by its layout, not
    // by its declared size, then the next attributes from the middle of
    // values, here a string of 1.7 GB.
    {"exr_channel_list_size_mismatch", [](const std::string& p) { readExr(p); }, "exr/channel_list_size_mismatch.exr",
     "cannot read the EXR file: attribute \"channels\" (a channel list) does not end where its size says"},
    {"exr_channel_list_size_mismatch_info", [](const std::string& p) { summarizeExr(p); },
     "exr/channel_list_size_mismatch.exr",
     "cannot read the EXR file: attribute \"channels\" (a channel list) does not end where its size says"},
    // A directory opened as a file throws std::ios_base::failure on the
    // first read, which main reported as an internal error (exit 4).
    {"hair_directory", [](const std::string& p) { loadHairFile(p); }, "", "is a directory"},
    {"exr_directory", [](const std::string& p) { readExr(p); }, "", "cannot open the EXR file: is a directory"},
    // It reads as empty: "malformed JSON" was true but no help.
    {"scene_directory", [](const std::string& p) { loadScene(p); }, "", "cannot open the scene file: is a directory"},
};

class LoaderRegression : public ::testing::TestWithParam<LoaderCase> {};

TEST_P(LoaderRegression, IsAnInputErrorNamingTheFileAndProblem) {
  const LoaderCase& c = GetParam();
  test::TemporaryDirectory directory;
  const std::string path = *c.file ? (kRegressions / c.file).string() : directory.path().string();
  try {
    c.load(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, LoaderRegression, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hairvk
