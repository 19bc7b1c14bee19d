#include "io/image_io.h"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>

#include <Iex.h>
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
#include "io/input_file.h"
#include "io/output_file.h"

namespace hairvk {

namespace {

// An EXR file's bytes as an OpenEXR input stream; a read past the end
// throws, as OpenEXR's own file stream does.
class ExrMemoryStream : public Imf::IStream {
 public:
  ExrMemoryStream(std::string_view bytes, const std::string& name) : Imf::IStream(name.c_str()), bytes_(bytes) {}

  bool read(char c[], int n) override {
    if (n < 0 || position_ > bytes_.size() || uint64_t(n) > bytes_.size() - position_)
      throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, bytes_.data() + position_, size_t(n));
    position_ += uint64_t(n);
    return position_ < bytes_.size();
  }
  uint64_t tellg() override { return position_; }
  void seekg(uint64_t position) override { position_ = position; }

 private:
  std::string_view bytes_;
  uint64_t position_ = 0;
};

// OpenEXR sizes its offset tables from a header as it opens the file, before
// the caller could look at the data window; its limit is process-wide and
// applies to writes too, so both set it.
void limitExrSize() {
  Imf::Header::setMaxImageSize(kMaxExrSide, kMaxExrSide);
  Imf::Header::setMaxTileSize(kMaxExrSide, kMaxExrSide);
}

// The value sizes of the attribute types OpenEXR 3.1 reads by their layout
// rather than by the size the header declares.
size_t fixedAttributeSize(std::string_view type) {
  static const std::pair<std::string_view, size_t> kSizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"box2d", 32}, {"int", 4}, {"float", 4}, {"double", 8}, {"compression", 1},
      {"lineOrder", 1}, {"envmap", 1}, {"deepImageState", 1}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16}, {"v3i", 12},
      {"v3f", 12}, {"v3d", 24}, {"m33f", 36}, {"m33d", 72}, {"m44f", 64}, {"m44d", 128}, {"chromaticities", 32},
      {"keycode", 28}, {"timecode", 8}, {"rational", 8}, {"tiledesc", 9}};
  for (const auto& [name, size] : kSizes)
    if (type == name) return size;
  return 0;
}

// OpenEXR 3.1 allocates an attribute's value at the size the header declares
// before it reads the value (a 500-byte file could make it allocate 2 GiB for
// one string, or a preview image of 2^32 x 2^32), and reads fixed-size types
// and channel lists by their layout, so a wrong size leaves it reading the
// next attribute from the middle of a value. Rejects such headers here,
// walking them as the format lays them out: the magic number, the version
// and flags, then per header attributes "name\0type\0", a 32-bit size and
// the value, up to an empty name; a multi-part file's headers end with an
// empty header. A truncated header is left to OpenEXR, which names it.
void checkExrAttributeSizes(std::string_view bytes, const std::string& name) {
  constexpr size_t kFirstHeader = 8;
  constexpr uint32_t kMultipartFlag = 1u << 12;
  if (bytes.size() < kFirstHeader) return;
  uint32_t version;
  std::memcpy(&version, bytes.data() + 4, 4);
  auto fail = [&](const std::string& attribute, const std::string& problem) {
    throw InputError(name + ": cannot read the EXR file: attribute \"" + attribute + "\" " + problem);
  };
  size_t at = kFirstHeader;
  bool headerHasAttributes = false;
  while (true) {
    const size_t nameEnd = bytes.find('\0', at);
    if (nameEnd == std::string_view::npos) return;
    if (nameEnd == at) {
      ++at;
      if (!(version & kMultipartFlag) || !headerHasAttributes) return;
      headerHasAttributes = false;
      continue;
    }
    const std::string attribute(bytes.substr(at, nameEnd - at));
    const size_t typeEnd = bytes.find('\0', nameEnd + 1);
    if (typeEnd == std::string_view::npos || bytes.size() - typeEnd - 1 < 4) return;
    const std::string_view type = bytes.substr(nameEnd + 1, typeEnd - nameEnd - 1);
    int32_t size;
    std::memcpy(&size, bytes.data() + typeEnd + 1, 4);
    at = typeEnd + 5;
    if (size < 0 || uint64_t(size) > bytes.size() - at)
      fail(attribute, "declares " + std::to_string(size) + " bytes, the file has " + std::to_string(bytes.size() - at) +
                          " left");
    const std::string_view value = bytes.substr(at, size_t(size));
    const size_t fixedSize = fixedAttributeSize(type);
    if (fixedSize && value.size() != fixedSize)
      fail(attribute, "of type " + std::string(type) + " declares " + std::to_string(size) + " bytes, not " +
                          std::to_string(fixedSize));
    if (type == "chlist") {
      // Channels "name\0" and 16 bytes each, then an empty name.
      size_t channel = 0;
      while (channel < value.size() && value[channel] != '\0') {
        const size_t channelNameEnd = value.find('\0', channel);
        if (channelNameEnd == std::string_view::npos) break;
        channel = channelNameEnd + 1 + 16;
      }
      if (channel + 1 != value.size()) fail(attribute, "(a channel list) does not end where its size says");
    }
    if (type == "preview" && value.size() >= 8) {
      uint32_t previewSize[2];
      std::memcpy(previewSize, value.data(), 8);
      if (8 + 4 * uint64_t(previewSize[0]) * previewSize[1] != value.size())
        fail(attribute, "holds a " + std::to_string(previewSize[0]) + "x" + std::to_string(previewSize[1]) +
                            " preview image in " + std::to_string(size) + " bytes");
    }
    at += value.size();
    headerHasAttributes = true;
  }
}

constexpr const char* kSceneHashAttribute = "hairvk:sceneHash";
constexpr const char* kSeedsAttribute = "hairvk:seeds";

std::string seedList(const std::vector<uint32_t>& seeds) {
  std::string list;
  for (uint32_t seed : seeds) list += (list.empty() ? "" : ",") + std::to_string(seed);
  return list;
}

// A whole-string unsigned 32-bit decimal.
bool parseSeed(std::string_view text, uint32_t& seed) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seed);
  return !text.empty() && error == std::errc() && end == text.data() + text.size();
}

// hairvk's attributes of a file's header into `out`, noting the first one
// that is present but unusable.
void readMetadata(const Imf::Header& h, ExrFile& out) {
  auto problem = [&](const std::string& text) {
    if (out.metadataProblem.empty()) out.metadataProblem = text;
  };
  if (auto* a = h.findTypedAttribute<Imf::IntAttribute>("spp")) {
    if (a->value() < 1) problem("attribute \"spp\" is " + std::to_string(a->value()) + ", not a sample count >= 1");
    else out.metadata.spp = uint32_t(a->value());
  }
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>("seed")) {
    if (!parseSeed(a->value(), out.metadata.seed))
      problem("attribute \"seed\" is \"" + a->value() + "\", not an integer in [0, 4294967295]");
  } else if (auto* a = h.findTypedAttribute<Imf::IntAttribute>("seed")) {
    // Files from before the seed was a string: an int, negative for seeds of 2^31 and above.
    out.metadata.seed = uint32_t(a->value());
  }
  if (auto* a = h.findTypedAttribute<Imf::DoubleAttribute>("renderTimeSeconds")) out.metadata.renderSeconds = a->value();
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>("scene")) out.metadata.scene = a->value();
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>("sampler")) out.metadata.sampler = a->value();
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>("pixelFilter")) out.metadata.pixelFilter = a->value();
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>(kSceneHashAttribute)) out.metadata.sceneHash = a->value();
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>(kSeedsAttribute)) {
    const std::string& text = a->value();
    for (size_t at = 0; at <= text.size();) {
      const size_t comma = std::min(text.find(',', at), text.size());
      uint32_t seed = 0;
      if (!parseSeed(std::string_view(text).substr(at, comma - at), seed)) {
        problem(std::string("attribute \"") + kSeedsAttribute + "\" is \"" + text.substr(0, 64) +
                "\", not a comma-separated list of integers in [0, 4294967295]");
        out.metadata.seeds.clear();
        break;
      }
      out.metadata.seeds.push_back(seed);
      at = comma + 1;
    }
  } else {
    out.metadata.seeds = {out.metadata.seed};
  }
}

void writeExr(const std::string& path, const RgbImage& image, const ImageMetadata& metadata) {
  limitExrSize();
  Imf::Header header(int(image.width), int(image.height));
  for (const char* channel : {"R", "G", "B"}) header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
  header.insert("spp", Imf::IntAttribute(int(metadata.spp)));
  header.insert("seed", Imf::StringAttribute(std::to_string(metadata.seed)));
  header.insert("renderTimeSeconds", Imf::DoubleAttribute(metadata.renderSeconds));
  header.insert("scene", Imf::StringAttribute(metadata.scene));
  if (!metadata.sceneHash.empty()) header.insert(kSceneHashAttribute, Imf::StringAttribute(metadata.sceneHash));
  header.insert(kSeedsAttribute, Imf::StringAttribute(seedList(metadata.seeds.empty() ? std::vector<uint32_t>{metadata.seed}
                                                                                       : metadata.seeds)));
  header.insert("sampler", Imf::StringAttribute(metadata.sampler));
  header.insert("pixelFilter", Imf::StringAttribute(metadata.pixelFilter));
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
  return parseExr(readInputFile(path, "the EXR file", kMaxExrFileBytes), path);
}

ExrFile parseExr(std::string_view bytes, const std::string& name) {
  checkExrAttributeSizes(bytes, name);
  limitExrSize();
  ExrFile out;
  try {
    ExrMemoryStream stream(bytes, name);
    Imf::InputFile file(stream);
    std::string channels;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
      channels += std::string(channels.empty() ? "" : ", ") + it.name();
    for (const char* channel : {"R", "G", "B"})
      if (!file.header().channels().findChannel(channel))
        throw InputError(name + ": has the channels " + (channels.empty() ? "(none)" : channels) + " but no " + channel +
                         "; expected R, G and B (an RGB image)");
    const Imath::Box2i window = file.header().dataWindow();
    out.image.width = uint32_t(window.max.x - window.min.x + 1);
    out.image.height = uint32_t(window.max.y - window.min.y + 1);
    out.image.pixels.assign(size_t(out.image.width) * out.image.height, glm::vec3(0));
    const size_t pixelStride = sizeof(glm::vec3);
    const size_t rowStride = pixelStride * out.image.width;
    // Slices are addressed by absolute pixel coordinates; Slice::Make shifts
    // the base by the data window in integers (a shifted pointer may point
    // outside the image, which is undefined behaviour).
    const char* pixels = (const char*)out.image.pixels.data();
    Imf::FrameBuffer frame;
    frame.insert("R", Imf::Slice::Make(Imf::FLOAT, pixels, window, pixelStride, rowStride));
    frame.insert("G", Imf::Slice::Make(Imf::FLOAT, pixels + sizeof(float), window, pixelStride, rowStride));
    frame.insert("B", Imf::Slice::Make(Imf::FLOAT, pixels + 2 * sizeof(float), window, pixelStride, rowStride));
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    readMetadata(file.header(), out);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(name + ": cannot read the EXR file: " + e.what());
  }
  return out;
}

}  // namespace hairvk
