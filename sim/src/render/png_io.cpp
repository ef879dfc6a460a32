// PNG files through libpng's simplified API, which converts any PNG to 8-bit RGBA and
// reports errors through png_image::message rather than longjmp.
#include <fmt/format.h>
#include <png.h>

#include <cstring>
#include <system_error>

#include "mrqp/error.hpp"
#include "mrqp/sim/renderer.hpp"

namespace mrqp {
namespace {

// Frees what libpng allocated for one png_image, on every path out.
struct PngImage {
  png_image image;
  PngImage() {
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
  }
  ~PngImage() { png_image_free(&image); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
};

}  // namespace

void writePng(const std::filesystem::path& file, const Image& image) {
  const std::size_t expected =
      static_cast<std::size_t>(std::max(image.width, 0)) * std::max(image.height, 0) * 4;
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != expected) {
    throw DataError(fmt::format("cannot write PNG file '{}': image {}x{} has {} bytes, expected {}",
                                file.string(), image.width, image.height, image.rgba.size(),
                                expected));
  }
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  PngImage png;
  png.image.width = static_cast<png_uint_32>(image.width);
  png.image.height = static_cast<png_uint_32>(image.height);
  png.image.format = PNG_FORMAT_RGBA;
  if (!png_image_write_to_file(&png.image, file.c_str(), 0, image.rgba.data(), 0, nullptr)) {
    throw DataError(
        fmt::format("cannot write PNG file '{}': {}", file.string(), png.image.message));
  }
}

Image readPng(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw DataError(fmt::format("cannot read PNG file '{}': no such file", file.string()));
  }
  PngImage png;
  if (!png_image_begin_read_from_file(&png.image, file.c_str())) {
    throw DataError(fmt::format("cannot read PNG file '{}': {}", file.string(), png.image.message));
  }
  png.image.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(png.image.width);
  out.height = static_cast<int>(png.image.height);
  out.rgba.resize(PNG_IMAGE_SIZE(png.image));
  if (!png_image_finish_read(&png.image, nullptr, out.rgba.data(), 0, nullptr)) {
    throw DataError(fmt::format("cannot read PNG file '{}': {}", file.string(), png.image.message));
  }
  return out;
}

}  // namespace mrqp
