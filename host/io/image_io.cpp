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
#include <ImfBoxAttribute.h>
#include <ImfChannelList.h>
#include <ImfChannelListAttribute.h>
#include <ImfChromaticitiesAttribute.h>
#include <ImfCompressionAttribute.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfLineOrderAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfVecAttribute.h>
#include <png.h>

#include "build_info.h"
#include "errors.h"
#include "io/input_file.h"
#include "io/output_file.h"
#include "io/scene.h"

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

// Walks an EXR file's headers as the format lays them out: the magic
// number, the version and flags, then per header attributes "name\0type\0",
// a 32-bit size and the value, up to an empty name; a multi-part file's
// headers end with an empty header. Calls visit(header, attribute, type,
// declaredSize, value) for each attribute, `value` what of it the bytes
// hold, and stops after one whose size does not fit or where the bytes end.
template <typename Visit>
void walkExrAttributes(std::string_view bytes, Visit visit) {
  constexpr size_t kFirstHeader = 8;
  constexpr uint32_t kMultipartFlag = 1u << 12;
  if (bytes.size() < kFirstHeader) return;
  uint32_t version;
  std::memcpy(&version, bytes.data() + 4, 4);
  size_t at = kFirstHeader;
  int header = 0;
  bool headerHasAttributes = false;
  while (true) {
    const size_t nameEnd = bytes.find('\0', at);
    if (nameEnd == std::string_view::npos) return;
    if (nameEnd == at) {
      ++at;
      if (!(version & kMultipartFlag) || !headerHasAttributes) return;
      ++header;
      headerHasAttributes = false;
      continue;
    }
    const std::string_view attribute = bytes.substr(at, nameEnd - at);
    const size_t typeEnd = bytes.find('\0', nameEnd + 1);
    if (typeEnd == std::string_view::npos || bytes.size() - typeEnd - 1 < 4) return;
    const std::string_view type = bytes.substr(nameEnd + 1, typeEnd - nameEnd - 1);
    int32_t size;
    std::memcpy(&size, bytes.data() + typeEnd + 1, 4);
    at = typeEnd + 5;
    const bool fits = size >= 0 && uint64_t(size) <= bytes.size() - at;
    const std::string_view value = bytes.substr(at, fits ? size_t(size) : bytes.size() - at);
    visit(header, attribute, type, size, value);
    if (!fits) return;
    at += value.size();
    headerHasAttributes = true;
  }
}

// OpenEXR 3.1 allocates an attribute's value at the size the header declares
// before it reads the value (a 500-byte file could make it allocate 2 GiB for
// one string, or a preview image of 2^32 x 2^32), and reads fixed-size types
// and channel lists by their layout, so a wrong size leaves it reading the
// next attribute from the middle of a value. Rejects such headers here. A
// truncated header is left to OpenEXR, which names it.
void checkExrAttributeSizes(std::string_view bytes, const std::string& name) {
  walkExrAttributes(bytes, [&](int, std::string_view attribute, std::string_view type, int32_t size,
                               std::string_view value) {
    auto fail = [&](const std::string& problem) {
      throw InputError(name + ": cannot read the EXR file: attribute \"" + std::string(attribute) + "\" " + problem);
    };
    if (size < 0 || size_t(size) != value.size())
      fail("declares " + std::to_string(size) + " bytes, the file has " + std::to_string(value.size()) + " left");
    const size_t fixedSize = fixedAttributeSize(type);
    if (fixedSize && value.size() != fixedSize)
      fail("of type " + std::string(type) + " declares " + std::to_string(size) + " bytes, not " +
           std::to_string(fixedSize));
    if (type == "chlist") {
      // Channels "name\0" and 16 bytes each, then an empty name.
      size_t channel = 0;
      while (channel < value.size() && value[channel] != '\0') {
        const size_t channelNameEnd = value.find('\0', channel);
        if (channelNameEnd == std::string_view::npos) break;
        channel = channelNameEnd + 1 + 16;
      }
      if (channel + 1 != value.size()) fail("(a channel list) does not end where its size says");
    }
    if (type == "preview" && value.size() >= 8) {
      uint32_t previewSize[2];
      std::memcpy(previewSize, value.data(), 8);
      if (8 + 4 * uint64_t(previewSize[0]) * previewSize[1] != value.size())
        fail("holds a " + std::to_string(previewSize[0]) + "x" + std::to_string(previewSize[1]) +
             " preview image in " + std::to_string(size) + " bytes");
    }
  });
}

constexpr const char* kSceneHashAttribute = "hairvk:sceneHash";
constexpr const char* kSeedsAttribute = "hairvk:seeds";
constexpr const char* kCommandLineAttribute = "hairvk:commandLine";
constexpr const char* kVersionAttribute = "hairvk:version";
constexpr const char* kGitCommitAttribute = "hairvk:gitCommit";
constexpr const char* kAovsAttribute = "hairvk:aovs";

Imath::M44f toImath(const Matrix4& m) {
  Imath::M44f out;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) out[row][column] = m[row][column];
  return out;
}

Matrix4 fromImath(const Imath::M44f& m) {
  Matrix4 out;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) out[row][column] = m[row][column];
  return out;
}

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
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>(kCommandLineAttribute)) out.metadata.commandLine = a->value();
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>(kAovsAttribute)) out.metadata.aovs = a->value();
  const auto* worldToCamera = h.findTypedAttribute<Imf::M44fAttribute>("worldToCamera");
  const auto* worldToNdc = h.findTypedAttribute<Imf::M44fAttribute>("worldToNDC");
  if (worldToCamera && worldToNdc)
    out.metadata.camera = CameraTransforms{fromImath(worldToCamera->value()), fromImath(worldToNdc->value())};
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>(kVersionAttribute)) out.writtenByVersion = a->value();
  if (auto* a = h.findTypedAttribute<Imf::StringAttribute>(kGitCommitAttribute)) out.writtenByCommit = a->value();
  if (auto* a = h.findTypedAttribute<Imf::ChromaticitiesAttribute>("chromaticities")) {
    const Imf::Chromaticities& c = a->value();
    out.chromaticities = Chromaticities{c.red.x, c.red.y, c.green.x, c.green.y, c.blue.x, c.blue.y, c.white.x, c.white.y};
  }
}

void writeExr(const std::string& path, const RgbImage& image, const ImageMetadata& metadata) {
  limitExrSize();
  Imf::Header header(int(image.width), int(image.height));
  for (const char* channel : {"R", "G", "B"}) header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
  for (const ImageChannel& channel : image.channels) header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
  if (!metadata.aovs.empty()) header.insert(kAovsAttribute, Imf::StringAttribute(metadata.aovs));
  header.insert("spp", Imf::IntAttribute(int(metadata.spp)));
  header.insert("seed", Imf::StringAttribute(std::to_string(metadata.seed)));
  header.insert("renderTimeSeconds", Imf::DoubleAttribute(metadata.renderSeconds));
  header.insert("scene", Imf::StringAttribute(metadata.scene));
  if (!metadata.sceneHash.empty()) header.insert(kSceneHashAttribute, Imf::StringAttribute(metadata.sceneHash));
  header.insert(kSeedsAttribute, Imf::StringAttribute(seedList(metadata.seeds.empty() ? std::vector<uint32_t>{metadata.seed}
                                                                                       : metadata.seeds)));
  header.insert("sampler", Imf::StringAttribute(metadata.sampler));
  header.insert("pixelFilter", Imf::StringAttribute(metadata.pixelFilter));
  if (!metadata.commandLine.empty()) header.insert(kCommandLineAttribute, Imf::StringAttribute(metadata.commandLine));
  if (metadata.camera) {
    header.insert("worldToCamera", Imf::M44fAttribute(toImath(metadata.camera->worldToCamera)));
    header.insert("worldToNDC", Imf::M44fAttribute(toImath(metadata.camera->worldToNdc)));
  }
  header.insert(kVersionAttribute, Imf::StringAttribute(kHairvkVersion));
  header.insert(kGitCommitAttribute, Imf::StringAttribute(kHairvkGitCommit));
  const Chromaticities& c = kRec709Chromaticities;
  header.insert("chromaticities", Imf::ChromaticitiesAttribute(Imf::Chromaticities(
                                      {c.redX, c.redY}, {c.greenX, c.greenY}, {c.blueX, c.blueY}, {c.whiteX, c.whiteY})));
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
    for (const ImageChannel& channel : image.channels)
      frame.insert(channel.name, Imf::Slice(Imf::FLOAT, (char*)channel.values.data(), sizeof(float),
                                            sizeof(float) * image.width));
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

// libpng reports errors through a callback that must not return; it jumps
// back to encodePngRows' setjmp with the message kept here.
struct PngWriteState {
  std::string bytes;
  std::string error;
};

extern "C" void onPngError(png_structp png, png_const_charp message) {
  static_cast<PngWriteState*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}

extern "C" void onPngWarning(png_structp, png_const_charp) {}

extern "C" void appendPngBytes(png_structp png, png_bytep data, size_t size) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  try {
    state->bytes.append(reinterpret_cast<const char*>(data), size);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");
  }
}

extern "C" void flushPngBytes(png_structp) {}

// The encoded file of `rows` (big-endian samples, RGB) into state.bytes;
// false with state.error on failure. Only plain pointers live across the
// setjmp, so libpng's longjmp skips no destructor.
bool encodePngRows(uint32_t width, uint32_t height, int bitDepth, png_bytepp rows, PngWriteState& state) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, onPngError, onPngWarning);
  if (!png) {
    state.error = "libpng could not start";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    state.error = "libpng could not start";
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &state, appendPngBytes, flushPngBytes);
  png_set_IHDR(png, info, width, height, bitDepth, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}


std::string numberText(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string pixelTypeName(Imf::PixelType type) {
  switch (type) {
    case Imf::HALF: return "half";
    case Imf::FLOAT: return "float";
    case Imf::UINT: return "uint";
    default: return "unknown";
  }
}

std::string compressionName(Imf::Compression compression) {
  static const char* const kNames[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"};
  return size_t(compression) < std::size(kNames) ? kNames[compression] : std::to_string(int(compression));
}

// An attribute's value as `hairvk info` prints it; types it does not know
// print their size.
std::string attributeText(const Imf::Attribute& attribute) {
  const std::string type = attribute.typeName();
  if (auto* a = dynamic_cast<const Imf::StringAttribute*>(&attribute)) return "\"" + a->value() + "\"";
  if (auto* a = dynamic_cast<const Imf::IntAttribute*>(&attribute)) return std::to_string(a->value());
  if (auto* a = dynamic_cast<const Imf::FloatAttribute*>(&attribute)) return numberText(a->value());
  if (auto* a = dynamic_cast<const Imf::DoubleAttribute*>(&attribute)) return numberText(a->value());
  if (auto* a = dynamic_cast<const Imf::V2fAttribute*>(&attribute))
    return "(" + numberText(a->value().x) + ", " + numberText(a->value().y) + ")";
  if (auto* a = dynamic_cast<const Imf::V2iAttribute*>(&attribute))
    return "(" + std::to_string(a->value().x) + ", " + std::to_string(a->value().y) + ")";
  if (auto* a = dynamic_cast<const Imf::Box2iAttribute*>(&attribute))
    return "(" + std::to_string(a->value().min.x) + ", " + std::to_string(a->value().min.y) + ") - (" +
           std::to_string(a->value().max.x) + ", " + std::to_string(a->value().max.y) + ")";
  if (auto* a = dynamic_cast<const Imf::CompressionAttribute*>(&attribute)) return compressionName(a->value());
  if (auto* a = dynamic_cast<const Imf::LineOrderAttribute*>(&attribute))
    return a->value() == Imf::INCREASING_Y ? "increasing y" : a->value() == Imf::DECREASING_Y ? "decreasing y" : "random y";
  if (auto* a = dynamic_cast<const Imf::ChromaticitiesAttribute*>(&attribute)) {
    const Imf::Chromaticities& c = a->value();
    auto xy = [](const Imath::V2f& v) { return "(" + numberText(v.x) + ", " + numberText(v.y) + ")"; };
    return "red " + xy(c.red) + " green " + xy(c.green) + " blue " + xy(c.blue) + " white " + xy(c.white);
  }
  if (auto* a = dynamic_cast<const Imf::M44fAttribute*>(&attribute)) {
    std::string text = "[";
    for (int row = 0; row < 4; ++row)
      for (int column = 0; column < 4; ++column)
        text += numberText(a->value()[row][column]) + (column < 3 ? " " : row < 3 ? "; " : "]");
    return text;
  }
  if (auto* a = dynamic_cast<const Imf::StringVectorAttribute*>(&attribute)) {
    std::string text;
    for (const std::string& item : a->value()) text += (text.empty() ? "\"" : ", \"") + item + "\"";
    return text;
  }
  if (auto* a = dynamic_cast<const Imf::ChannelListAttribute*>(&attribute)) {
    std::string text;
    for (auto it = a->value().begin(); it != a->value().end(); ++it)
      text += (text.empty() ? "" : ", ") + std::string(it.name()) + " " + pixelTypeName(it.channel().type);
    return text;
  }
  return "(" + type + ", not shown)";
}

// The header checks every read makes, then `read` on the opened file;
// OpenEXR's exceptions become InputErrors naming the file.
template <typename Read>
void withExrFile(std::string_view bytes, const std::string& name, Read read) {
  checkExrAttributeSizes(bytes, name);
  limitExrSize();
  try {
    ExrMemoryStream stream(bytes, name);
    Imf::InputFile file(stream);
    read(file);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(name + ": cannot read the EXR file: " + e.what());
  }
}

}  // namespace

const ImageChannel* RgbImage::channel(std::string_view name) const {
  for (const ImageChannel& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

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
    writePng(path, image, PngBitDepth::Eight);
}

void writePng(const std::string& path, const RgbImage& image, PngBitDepth depth, double scale) {
  const int bytesPerSample = depth == PngBitDepth::Eight ? 1 : 2;
  const double maxCode = depth == PngBitDepth::Eight ? 255 : 65535;
  const size_t rowBytes = size_t(image.width) * 3 * bytesPerSample;
  std::vector<png_byte> samples(rowBytes * image.height);
  std::vector<png_bytep> rows(image.height);
  for (uint32_t y = 0; y < image.height; ++y) {
    rows[y] = samples.data() + rowBytes * y;
    for (uint32_t x = 0; x < image.width; ++x)
      for (int k = 0; k < 3; ++k) {
        const double value = double(image.pixels[size_t(y) * image.width + x][k]) * scale;
        const double clamped = std::isfinite(value) ? std::clamp(value, 0.0, 1.0) : 0.0;
        const auto code = uint16_t(std::lround(maxCode * linearToSrgb(clamped)));
        png_bytep sample = rows[y] + (size_t(x) * 3 + k) * bytesPerSample;
        if (bytesPerSample == 1) {
          sample[0] = png_byte(code);
        } else {  // PNG stores 16-bit samples most significant byte first
          sample[0] = png_byte(code >> 8);
          sample[1] = png_byte(code & 0xFF);
        }
      }
  }
  PngWriteState state;
  if (!encodePngRows(image.width, image.height, 8 * bytesPerSample, rows.data(), state))
    throw InputError(path + ": cannot write the PNG file: " + state.error);
  writeFileAtomically(path, state.bytes);
}

std::optional<ImageSize> exrImageSize(std::string_view headerBytes) {
  std::optional<ImageSize> size;
  uint32_t channels = 0;
  walkExrAttributes(headerBytes, [&](int header, std::string_view attribute, std::string_view type, int32_t,
                                     std::string_view value) {
    if (header != 0) return;
    if (attribute == "channels" && type == "chlist") {
      // Channels "name\0" and 16 bytes each, then an empty name.
      for (size_t at = 0; at < value.size() && value[at] != '\0'; ++channels) {
        const size_t nameEnd = value.find('\0', at);
        if (nameEnd == std::string_view::npos) break;
        at = nameEnd + 1 + 16;
      }
    }
    if (attribute != "dataWindow" || type != "box2i" || value.size() != 16) return;
    int32_t box[4];  // xMin, yMin, xMax, yMax
    std::memcpy(box, value.data(), sizeof box);
    size = ImageSize{int64_t(box[2]) - box[0] + 1, int64_t(box[3]) - box[1] + 1};
  });
  if (size) size->channels = channels;
  return size;
}

ExrFile readExr(const std::string& path, ExrChannels channels) {
  return parseExr(readInputFile(path, "the EXR file", kMaxExrFileBytes), path, channels);
}

ExrFile parseExr(std::string_view bytes, const std::string& name, ExrChannels channels) {
  ExrFile out;
  withExrFile(bytes, name, [&](Imf::InputFile& file) {
    std::string channelList;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
      channelList += std::string(channelList.empty() ? "" : ", ") + it.name();
    for (const char* channel : {"R", "G", "B"})
      if (!file.header().channels().findChannel(channel))
        throw InputError(name + ": has the channels " + (channelList.empty() ? "(none)" : channelList) + " but no " + channel +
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
    // The passes its hairvk:aovs names, those of them it has (the caller
    // says which it needs), when asked for.
    const auto* aovs = file.header().findTypedAttribute<Imf::StringAttribute>(kAovsAttribute);
    if (channels == ExrChannels::ColourAndAovs && aovs) {
      AovSet set;
      try {
        set = parseAovList(aovs->value(), std::string(kAovsAttribute));
      } catch (const InputError& e) {
        out.metadataProblem = std::string("attribute ") + e.what();
      }
      for (const std::string& channel : aovChannelNames(set)) {
        const Imf::Channel* c = file.header().channels().findChannel(channel);
        if (c && c->xSampling == 1 && c->ySampling == 1) out.image.channels.push_back({channel, {}});
      }
    }
    for (ImageChannel& channel : out.image.channels) {
      channel.values.assign(out.image.pixels.size(), 0.0f);
      frame.insert(channel.name, Imf::Slice::Make(Imf::FLOAT, channel.values.data(), window, sizeof(float),
                                                  sizeof(float) * out.image.width));
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    readMetadata(file.header(), out);
  });
  return out;
}

ExrSummary summarizeExr(const std::string& path) {
  return summarizeExr(readInputFile(path, "the EXR file", kMaxExrFileBytes), path);
}

ExrSummary summarizeExr(std::string_view bytes, const std::string& name) {
  ExrSummary summary;
  withExrFile(bytes, name, [&](Imf::InputFile& file) {
    const Imf::Header& header = file.header();
    for (auto it = header.begin(); it != header.end(); ++it)
      summary.attributes.push_back({it.name(), it.attribute().typeName(), attributeText(it.attribute())});
    const Imath::Box2i window = header.dataWindow();
    summary.width = uint32_t(window.max.x - window.min.x + 1);
    summary.height = uint32_t(window.max.y - window.min.y + 1);
    // Every channel as float, a band of rows and a group of channels at a
    // time, so any image (a header may list thousands of channels) needs at
    // most kBufferValues floats.
    std::vector<std::string> names;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
      names.push_back(it.name());
      summary.channels.push_back({it.name(), pixelTypeName(it.channel().type)});
    }
    const size_t channelCount = names.size();
    std::vector<double> finiteSum(channelCount, 0);
    std::vector<uint64_t> finiteCount(channelCount, 0);
    constexpr int kBandRows = 64;
    constexpr size_t kBufferValues = size_t(1) << 24;
    const size_t bandPixels = size_t(summary.width) * kBandRows;
    const size_t groupSize = std::max<size_t>(1, kBufferValues / bandPixels);
    std::vector<float> band(bandPixels * std::min(groupSize, std::max<size_t>(channelCount, 1)));
    for (size_t first = 0; first < channelCount; first += groupSize) {
      const size_t group = std::min(groupSize, channelCount - first);
      const size_t pixelStride = sizeof(float) * group;
      for (int y0 = window.min.y; y0 <= window.max.y; y0 += kBandRows) {
        const int y1 = std::min(window.max.y, y0 + kBandRows - 1);
        const Imath::Box2i bandWindow(Imath::V2i(window.min.x, y0), Imath::V2i(window.max.x, y1));
        Imf::FrameBuffer frame;
        for (size_t c = 0; c < group; ++c)
          frame.insert(names[first + c], Imf::Slice::Make(Imf::FLOAT, band.data() + c, bandWindow, pixelStride,
                                                          pixelStride * summary.width));
        file.setFrameBuffer(frame);
        file.readPixels(y0, y1);
        const size_t values = size_t(y1 - y0 + 1) * summary.width;
        for (size_t i = 0; i < values; ++i)
          for (size_t c = 0; c < group; ++c) {
            const float value = band[i * group + c];
            if (std::isfinite(value)) {
              finiteSum[first + c] += value;
              ++finiteCount[first + c];
            } else {
              ++summary.channels[first + c].nonFinite;
            }
          }
      }
    }
    for (size_t c = 0; c < channelCount; ++c)
      summary.channels[c].finiteMean = finiteCount[c] ? finiteSum[c] / double(finiteCount[c]) : 0;
  });
  return summary;
}

}  // namespace hairvk
