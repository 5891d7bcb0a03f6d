#include "view/camera_channel.hpp"

// clang-format off
#include <csetjmp>
#include <cstdio>  // jpeglib.h needs FILE
#include <jpeglib.h>
// clang-format on

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "view/base64.hpp"
#include "view/schemas.hpp"

namespace haptel::view {

namespace {

// libjpeg reports errors by calling error_exit, which must not return: it jumps back to encode_rgb.
struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char text[JMSG_LENGTH_MAX];
};

void jump_out(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<JpegError*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->text);
  std::longjmp(err->jump, 1);
}

// Only trivially destructible locals here: a longjmp skips destructors. Returns false with `err.text`.
bool encode_rgb(const Image& image, int quality, unsigned char** out, unsigned long* out_size, JpegError& err) {
  jpeg_compress_struct cinfo{};
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jump_out;
  if (setjmp(err.jump)) {
    jpeg_destroy_compress(&cinfo);
    return false;
  }
  jpeg_create_compress(&cinfo);
  jpeg_mem_dest(&cinfo, out, out_size);
  cinfo.image_width = image.width;
  cinfo.image_height = image.height;
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  const std::size_t row = 3u * image.width;
  while (cinfo.next_scanline < cinfo.image_height) {
    auto* line = const_cast<JSAMPLE*>(image.rgb.data() + cinfo.next_scanline * row);  // libjpeg's API is not const
    jpeg_write_scanlines(&cinfo, &line, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  return true;
}

std::string base64_of(const std::vector<uint8_t>& bytes) {
  return base64(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

Channel camera_channel() { return {kCameraChannel, "/camera", "foxglove.CompressedImage", compressed_image_schema()}; }

std::vector<uint8_t> encode_jpeg(const Image& image, int quality) {
  if (image.width == 0 || image.height == 0 || image.rgb.size() != 3u * image.width * image.height)
    throw std::runtime_error("camera: image of " + std::to_string(image.rgb.size()) + " bytes is not " +
                             std::to_string(image.width) + " x " + std::to_string(image.height) + " RGB");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  JpegError err{};
  const bool ok = encode_rgb(image, quality, &out, &size, err);
  std::vector<uint8_t> jpeg;
  if (ok) jpeg.assign(out, out + size);
  std::free(out);  // jpeg_mem_dest's buffer
  if (!ok) throw std::runtime_error(std::string("camera: JPEG encoding failed: ") + err.text);
  return jpeg;
}

std::string camera_message(const Image& image, const std::string& frame_id) {
  const int64_t t_ns = image.t_ns < 0 ? 0 : image.t_ns;
  const nlohmann::json msg = {{"timestamp", {{"sec", t_ns / 1'000'000'000}, {"nsec", t_ns % 1'000'000'000}}},
                              {"frame_id", frame_id},
                              {"data", base64_of(encode_jpeg(image))},
                              {"format", "jpeg"}};
  return msg.dump();
}

}  // namespace haptel::view
