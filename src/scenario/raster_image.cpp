#include "raster_image.hpp"

#include <png.h>

#include <cctype>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace coopmmr::scenario {

namespace {

RasterImage ReadPng(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str()))
    throw std::runtime_error(fmt::format("not a readable PNG ({})", image.message));
  // Keep the file's own channels (grey or colour, with or without alpha), 8 bits each.
  image.format &= PNG_FORMAT_FLAG_ALPHA | PNG_FORMAT_FLAG_COLOR;
  std::vector<png_byte> bytes(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, bytes.data(), 0, nullptr))
    throw std::runtime_error(fmt::format("cannot decode the PNG ({})", image.message));
  RasterImage r;
  r.cols = static_cast<int>(image.width);
  r.rows = static_cast<int>(image.height);
  r.channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(image.format));
  r.samples.assign(bytes.begin(), bytes.end());
  return r;
}

// A netpbm header token: digits or a magic number, '#' comments skipped.
class PnmReader {
 public:
  explicit PnmReader(std::string data) : d_(std::move(data)) {}

  std::string Token() {
    for (;;) {
      while (i_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[i_]))) ++i_;
      if (i_ < d_.size() && d_[i_] == '#') {
        while (i_ < d_.size() && d_[i_] != '\n') ++i_;
        continue;
      }
      break;
    }
    const std::size_t start = i_;
    while (i_ < d_.size() && !std::isspace(static_cast<unsigned char>(d_[i_]))) ++i_;
    if (start == i_) throw std::runtime_error("the PGM/PPM header ends early");
    return d_.substr(start, i_ - start);
  }
  int Number(int lo, int hi, const char* what) {
    const std::string t = Token();
    int v = 0;
    for (char c : t) {
      if (!std::isdigit(static_cast<unsigned char>(c)) || v > 1'000'000) throw std::runtime_error(fmt::format("bad {} '{}'", what, t));
      v = v * 10 + (c - '0');
    }
    if (v < lo || v > hi) throw std::runtime_error(fmt::format("{} {} is outside [{}, {}]", what, v, lo, hi));
    return v;
  }
  // Binary samples start after exactly one whitespace byte.
  std::size_t BinaryStart() const { return i_ + 1; }
  const std::string& data() const { return d_; }

 private:
  std::string d_;
  std::size_t i_ = 0;
};

RasterImage ReadPnm(std::string data) {
  PnmReader in(std::move(data));
  const std::string magic = in.Token();
  if (magic != "P5" && magic != "P6" && magic != "P2")
    throw std::runtime_error(fmt::format("unsupported netpbm kind '{}' (P2, P5 and P6 are read)", magic));
  RasterImage r;
  r.channels = magic == "P6" ? 3 : 1;
  r.cols = in.Number(1, 1 << 20, "width");
  r.rows = in.Number(1, 1 << 20, "height");
  r.maxval = in.Number(1, 65535, "maxval");
  const std::size_t n = static_cast<std::size_t>(r.cols) * r.rows * r.channels;
  r.samples.resize(n);
  if (magic == "P2") {
    for (std::size_t k = 0; k < n; ++k) r.samples[k] = static_cast<std::uint16_t>(in.Number(0, r.maxval, "sample"));
    return r;
  }
  const std::size_t bytes = r.maxval > 255 ? 2 : 1;
  const std::string& d = in.data();
  const std::size_t start = in.BinaryStart();
  if (d.size() < start + n * bytes)
    throw std::runtime_error(fmt::format("the image data is truncated ({} of {} bytes)", d.size() - std::min(d.size(), start), n * bytes));
  for (std::size_t k = 0; k < n; ++k) {
    const auto hi = static_cast<unsigned char>(d[start + k * bytes]);
    r.samples[k] = bytes == 1 ? hi : static_cast<std::uint16_t>(hi << 8 | static_cast<unsigned char>(d[start + 2 * k + 1]));
  }
  return r;
}

}  // namespace

RasterImage ReadRasterImage(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open it (missing or unreadable)");
  std::string data{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  if (data.size() >= 8 && data.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return ReadPng(path);
  if (data.size() >= 2 && data[0] == 'P') return ReadPnm(std::move(data));
  throw std::runtime_error("neither PNG nor PGM/PPM");
}

}  // namespace coopmmr::scenario
