#include "render/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <unistd.h>
#include <zlib.h>

#include "errors.h"
#include "output_file.h"

namespace hairvk {

namespace {

std::string temporaryPathFor(const std::string& path) {
  // Keeps the extension: OpenEXR does not care, but a reader of the
  // directory sees what the file is.
  std::filesystem::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
}

void writeExr(const std::string& path, const RgbImage& image, const ImageMetadata& metadata) {
  Imf::Header header(int(image.width), int(image.height));
  for (const char* channel : {"R", "G", "B"}) header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
  header.insert("spp", Imf::IntAttribute(int(metadata.spp)));
  header.insert("seed", Imf::IntAttribute(int(metadata.seed)));
  header.insert("renderTimeSeconds", Imf::DoubleAttribute(metadata.renderSeconds));
  header.insert("scene", Imf::StringAttribute(metadata.scene));
  const std::string temporary = temporaryPathFor(path);
  try {
    Imf::OutputFile file(temporary.c_str(), header);
    Imf::FrameBuffer frame;
    const size_t pixelStride = sizeof(glm::vec3);
    const size_t rowStride = pixelStride * image.width;
    char* base = (char*)image.pixels.data();
    frame.insert("R", Imf::Slice(Imf::FLOAT, base, pixelStride, rowStride));
    frame.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), pixelStride, rowStride));
    frame.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), pixelStride, rowStride));
    file.setFrameBuffer(frame);
    file.writePixels(int(image.height));
  } catch (const std::exception& e) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot write the EXR file: " + e.what());
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot rename the finished file into place");
  }
}

void appendBigEndian(std::string& out, uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(char((value >> shift) & 0xFF));
}

void appendPngChunk(std::string& out, const char* type, const std::string& data) {
  appendBigEndian(out, uint32_t(data.size()));
  std::string typed = std::string(type, 4) + data;
  out += typed;
  appendBigEndian(out, uint32_t(crc32(0, (const Bytef*)typed.data(), uInt(typed.size()))));
}

// PNG (ISO/IEC 15948): signature, IHDR (8-bit RGB), one zlib-compressed IDAT
// of filter-type-0 rows, IEND.
std::string encodePng(const RgbImage& image) {
  std::string rows;
  rows.reserve(size_t(image.height) * (1 + 3 * size_t(image.width)));
  for (uint32_t y = 0; y < image.height; ++y) {
    rows.push_back(0);
    for (uint32_t x = 0; x < image.width; ++x) {
      const glm::vec3& c = image.pixels[size_t(y) * image.width + x];
      for (int k = 0; k < 3; ++k) {
        double v = std::isfinite(c[k]) ? std::clamp(double(c[k]), 0.0, 1.0) : 0.0;
        rows.push_back(char(uint8_t(std::lround(255 * linearToSrgb(v)))));
      }
    }
  }
  uLongf compressedSize = compressBound(uLong(rows.size()));
  std::string compressed(compressedSize, '\0');
  if (compress2((Bytef*)compressed.data(), &compressedSize, (const Bytef*)rows.data(), uLong(rows.size()), 6) != Z_OK)
    throw std::runtime_error("zlib compression failed");
  compressed.resize(compressedSize);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  appendBigEndian(ihdr, image.width);
  appendBigEndian(ihdr, image.height);
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, adaptive filtering, no interlace
  appendPngChunk(png, "IHDR", ihdr);
  appendPngChunk(png, "IDAT", compressed);
  appendPngChunk(png, "IEND", "");
  return png;
}

}  // namespace

double linearToSrgb(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

ImageFormat imageFormatOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".exr") return ImageFormat::Exr;
  if (ext == ".png") return ImageFormat::Png;
  throw InputError(path + ": expected an output file name ending in .exr or .png");
}

void writeImage(const std::string& path, const RgbImage& image, const ImageMetadata& metadata) {
  if (imageFormatOf(path) == ImageFormat::Exr)
    writeExr(path, image, metadata);
  else
    writeFileAtomically(path, encodePng(image));
}

ExrFile readExr(const std::string& path) {
  ExrFile out;
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    out.image.width = uint32_t(window.max.x - window.min.x + 1);
    out.image.height = uint32_t(window.max.y - window.min.y + 1);
    out.image.pixels.assign(size_t(out.image.width) * out.image.height, glm::vec3(0));
    const size_t pixelStride = sizeof(glm::vec3);
    const size_t rowStride = pixelStride * out.image.width;
    // Slices are addressed by absolute pixel coordinates: shift the base.
    char* base = (char*)out.image.pixels.data() - window.min.x * pixelStride - window.min.y * rowStride;
    Imf::FrameBuffer frame;
    frame.insert("R", Imf::Slice(Imf::FLOAT, base, pixelStride, rowStride));
    frame.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), pixelStride, rowStride));
    frame.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), pixelStride, rowStride));
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    const Imf::Header& h = file.header();
    if (auto* a = h.findTypedAttribute<Imf::IntAttribute>("spp")) out.metadata.spp = uint32_t(a->value());
    if (auto* a = h.findTypedAttribute<Imf::IntAttribute>("seed")) out.metadata.seed = uint32_t(a->value());
    if (auto* a = h.findTypedAttribute<Imf::DoubleAttribute>("renderTimeSeconds")) out.metadata.renderSeconds = a->value();
    if (auto* a = h.findTypedAttribute<Imf::StringAttribute>("scene")) out.metadata.scene = a->value();
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read the EXR file: " + e.what());
  }
  return out;
}

}  // namespace hairvk
