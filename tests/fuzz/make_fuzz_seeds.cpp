// Writes the generated seed inputs of the fuzz targets: small .hair files
// (every optional array, default segments, points only) and small EXR
// images (hairvk's own writer, then each OpenEXR compression, a tiled file,
// half channels and a data window off the origin), HDR maps, and pairs of
// renders for fuzz_merge (tests/fuzz/fuzz_merge.cpp's layout).
// usage: make_fuzz_seeds HAIR_DIR EXR_DIR HDR_DIR MERGE_DIR
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <ImfTiledRgbaFile.h>

#include "hair_file_bytes.h"
#include "hdr_file_bytes.h"
#include "io/image_io.h"

namespace {

namespace fs = std::filesystem;

// The two-strand model with some of its arrays: the rest from the header's
// defaults.
void writeHairSeed(const fs::path& path, uint32_t arrays) {
  hairvk::test::HairFileContents c = hairvk::test::twoStrandHair();
  c.arrays = arrays;
  if (!(arrays & 1)) {
    c.segments.clear();
    c.strandCount = 1;
    c.defaultSegments = 4;
  }
  if (!(arrays & 4)) c.thickness.clear();
  if (!(arrays & 8)) c.transparency.clear();
  if (!(arrays & 16)) c.colors.clear();
  std::ofstream(path, std::ios::binary) << hairvk::test::hairFileBytes(c);
}

constexpr int kWidth = 8, kHeight = 4;

hairvk::RgbImage gradient() {
  hairvk::RgbImage image{kWidth, kHeight, {}};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) image.pixels.emplace_back(x / 8.0f, y / 4.0f, 0.25f);
  return image;
}

Imf::FrameBuffer frameOf(const hairvk::RgbImage& image, const Imath::Box2i& window) {
  Imf::FrameBuffer frame;
  const size_t pixel = sizeof(glm::vec3), row = pixel * image.width;
  const char* pixels = reinterpret_cast<const char*>(image.pixels.data());
  frame.insert("R", Imf::Slice::Make(Imf::FLOAT, pixels, window, pixel, row));
  frame.insert("G", Imf::Slice::Make(Imf::FLOAT, pixels + sizeof(float), window, pixel, row));
  frame.insert("B", Imf::Slice::Make(Imf::FLOAT, pixels + 2 * sizeof(float), window, pixel, row));
  return frame;
}

Imf::Header headerOf(Imf::Compression compression, const Imath::Box2i& window) {
  Imf::Header header(window, window);
  header.compression() = compression;
  for (const char* channel : {"R", "G", "B"}) header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
  return header;
}

void writeScanlineSeed(const fs::path& path, Imf::Compression compression, const Imath::Box2i& window) {
  const hairvk::RgbImage image = gradient();
  Imf::OutputFile file(path.c_str(), headerOf(compression, window));
  file.setFrameBuffer(frameOf(image, window));
  file.writePixels(kHeight);
}

// Half channels, as most environment maps are stored.
std::vector<Imf::Rgba> halfGradient() {
  std::vector<Imf::Rgba> pixels;
  for (const glm::vec3& p : gradient().pixels) pixels.emplace_back(p.x, p.y, p.z);
  return pixels;
}

void writeHalfSeed(const fs::path& path) {
  std::vector<Imf::Rgba> pixels = halfGradient();
  Imf::RgbaOutputFile file(path.c_str(), kWidth, kHeight, Imf::WRITE_RGB, 1, Imath::V2f(0, 0), 1, Imf::INCREASING_Y,
                           Imf::PIZ_COMPRESSION);
  file.setFrameBuffer(pixels.data(), 1, kWidth);
  file.writePixels(kHeight);
}

void writeTiledSeed(const fs::path& path) {
  std::vector<Imf::Rgba> pixels = halfGradient();
  Imf::TiledRgbaOutputFile file(path.c_str(), kWidth, kHeight, 4, 4, Imf::ONE_LEVEL, Imf::ROUND_DOWN, Imf::WRITE_RGB);
  file.setFrameBuffer(pixels.data(), 1, kWidth);
  file.writeTiles(0, file.numXTiles() - 1, 0, file.numYTiles() - 1);
}

// A 16 x 4 map with runs and literals, run-length encoded and flat, and a
// 3 x 2 one (too narrow to encode).
void writeHdrSeeds(const fs::path& dir) {
  std::vector<hairvk::test::Rgbe> texels;
  for (uint32_t i = 0; i < 16 * 4; ++i)
    texels.push_back({uint8_t(i < 20 ? 200 : 17 * i), uint8_t(128 + i % 3), uint8_t(i), uint8_t(120 + i / 16)});
  std::ofstream(dir / "rle.hdr", std::ios::binary) << hairvk::test::hdrFileBytes(16, 4, texels, true);
  std::ofstream(dir / "flat.hdr", std::ios::binary) << hairvk::test::hdrFileBytes(16, 4, texels, false);
  texels.resize(6);
  std::ofstream(dir / "narrow.hdr", std::ios::binary) << hairvk::test::hdrFileBytes(3, 2, texels, false);
}

std::string fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Two renders of one scene as fuzz_merge reads them: the first's size in 4
// little-endian bytes, its EXR, the second's.
void writeMergeSeed(const fs::path& path, const std::string& first, const std::string& second) {
  const uint32_t size = uint32_t(first.size());
  const char prefix[4] = {char(size & 0xFF), char(size >> 8 & 0xFF), char(size >> 16 & 0xFF), char(size >> 24)};
  std::ofstream(path, std::ios::binary) << std::string(prefix, 4) << first << second;
}

// Pairs that merge (colour alone, and with every pass) and pairs that must
// be refused (a repeated seed, another scene).
void writeMergeSeeds(const fs::path& dir, const fs::path& scratch) {
  auto renderBytes = [&](hairvk::ImageMetadata metadata, bool withAovs) {
    hairvk::RgbImage image = gradient();
    if (withAovs) {
      metadata.aovs = "alpha,depth,normal,tangent,variance,samples";
      for (const char* channel : {"A", "Z", "N.X", "N.Y", "N.Z", "T.X", "T.Y", "T.Z", "variance.R", "variance.G",
                                  "variance.B", "samples"})
        image.channels.push_back({channel, std::vector<float>(image.pixels.size(), 0.5f)});
    }
    const fs::path file = scratch / "part.exr";
    hairvk::writeImage(file.string(), image, metadata);
    return fileBytes(file);
  };
  const hairvk::ImageMetadata part{4, 1, 0.5, "seed.json", "fnv1a64:0123456789abcdef", {1}};
  hairvk::ImageMetadata other = part;
  other.seed = 2;
  other.seeds = {2};
  hairvk::ImageMetadata elsewhere = other;
  elsewhere.sceneHash = "fnv1a64:fedcba9876543210";
  writeMergeSeed(dir / "colour.bin", renderBytes(part, false), renderBytes(other, false));
  writeMergeSeed(dir / "aovs.bin", renderBytes(part, true), renderBytes(other, true));
  writeMergeSeed(dir / "repeated_seed.bin", renderBytes(part, false), renderBytes(part, false));
  writeMergeSeed(dir / "other_scene.bin", renderBytes(part, false), renderBytes(elsewhere, false));
  fs::remove(scratch / "part.exr");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fputs("usage: make_fuzz_seeds HAIR_DIR EXR_DIR HDR_DIR MERGE_DIR\n", stderr);
    return 2;
  }
  const fs::path hairDir = argv[1], exrDir = argv[2], hdrDir = argv[3], mergeDir = argv[4];
  fs::create_directories(hairDir);
  fs::create_directories(exrDir);
  fs::create_directories(hdrDir);
  fs::create_directories(mergeDir);
  writeHdrSeeds(hdrDir);
  writeMergeSeeds(mergeDir, exrDir);
  writeHairSeed(hairDir / "all_arrays.hair", 0x1F);
  writeHairSeed(hairDir / "default_segments.hair", 0x02 | 0x04);
  writeHairSeed(hairDir / "segments_and_points.hair", 0x03);

  hairvk::writeImage((exrDir / "hairvk.exr").string(), gradient(), hairvk::ImageMetadata{16, 3, 1.5, "seed.json", "fnv1a64:0123456789abcdef", {3}});
  const Imath::Box2i origin(Imath::V2i(0, 0), Imath::V2i(kWidth - 1, kHeight - 1));
  const struct {
    const char* name;
    Imf::Compression compression;
  } compressions[] = {{"none", Imf::NO_COMPRESSION}, {"rle", Imf::RLE_COMPRESSION},   {"zips", Imf::ZIPS_COMPRESSION},
                      {"piz", Imf::PIZ_COMPRESSION}, {"pxr24", Imf::PXR24_COMPRESSION}, {"b44", Imf::B44_COMPRESSION},
                      {"b44a", Imf::B44A_COMPRESSION}, {"dwaa", Imf::DWAA_COMPRESSION}};
  for (const auto& c : compressions) writeScanlineSeed(exrDir / (std::string(c.name) + ".exr"), c.compression, origin);
  writeHalfSeed(exrDir / "half_piz.exr");
  writeScanlineSeed(exrDir / "offset_window.exr", Imf::NO_COMPRESSION,
                    Imath::Box2i(Imath::V2i(-3, 5), Imath::V2i(-3 + kWidth - 1, 5 + kHeight - 1)));
  writeTiledSeed(exrDir / "tiled.exr");
  return 0;
}
