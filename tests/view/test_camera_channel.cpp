// The /camera channel: a frame's JPEG decodes (by OpenCV, an independent decoder) to its pixels, colours
// in place; and a real trial (the `haptel` executable, the Bullet backend's wrist camera on, rendered with
// EGL) records the camera's frames on /camera at its rate, each a picture of the scene.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "view/base64.hpp"
#include "view/camera_channel.hpp"
#include "view/mcap_reader.hpp"

extern char** environ;
namespace fs = std::filesystem;
using haptel::view::Image;

namespace {

std::vector<uint8_t> unbase64(const std::string& text) {
  std::vector<uint8_t> out;
  uint32_t bits = 0;
  int n = 0;
  for (const char ch : text) {
    int v = -1;
    if (ch >= 'A' && ch <= 'Z') v = ch - 'A';
    if (ch >= 'a' && ch <= 'z') v = ch - 'a' + 26;
    if (ch >= '0' && ch <= '9') v = ch - '0' + 52;
    if (ch == '+') v = 62;
    if (ch == '/') v = 63;
    if (v < 0) continue;  // '=' padding
    bits = (bits << 6) | static_cast<uint32_t>(v);
    n += 6;
    if (n >= 8) {
      n -= 8;
      out.push_back(static_cast<uint8_t>((bits >> n) & 0xff));
    }
  }
  return out;
}

cv::Mat decode(const std::vector<uint8_t>& jpeg) { return cv::imdecode(cv::Mat(jpeg), cv::IMREAD_COLOR); }

// Left half red, right half a blue gradient downwards.
Image test_image(uint32_t w, uint32_t h) {
  Image im{123, w, h, std::vector<uint8_t>(3u * w * h)};
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      uint8_t* p = &im.rgb[3u * (y * w + x)];
      p[0] = x < w / 2 ? 220 : 0;
      p[1] = 0;
      p[2] = x < w / 2 ? 0 : static_cast<uint8_t>(255u * y / h);
    }
  return im;
}

int run(const std::vector<std::string>& args) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// RFC 4648's own test vectors (section 10), and a byte above 0x7f.
TEST(Base64, EncodesTheRfc4648TestVectors) {
  using haptel::view::base64;
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\xfe", 2)), "//4=");
}

TEST(CameraChannel, TheJpegDecodesToTheFramesPixels) {
  const Image im = test_image(64, 48);
  const cv::Mat bgr = decode(haptel::view::encode_jpeg(im));
  ASSERT_EQ(bgr.cols, 64);
  ASSERT_EQ(bgr.rows, 48);
  double err = 0;
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c)  // OpenCV decodes to B, G, R
        err += std::abs(bgr.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x))[2 - c] -
                        im.rgb[3u * (y * im.width + x) + static_cast<uint32_t>(c)]);
  EXPECT_LT(err / (3.0 * im.width * im.height), 6.0) << "mean error per channel at quality 80";
  EXPECT_GT(bgr.at<cv::Vec3b>(24, 8)[2], 180) << "left is red";
  EXPECT_GT(bgr.at<cv::Vec3b>(44, 56)[0], 180) << "bottom right is blue";
  EXPECT_LT(bgr.at<cv::Vec3b>(2, 56)[0], 40) << "top right is dark";
}

TEST(CameraChannel, TheMessageIsACompressedImageOfTheFrameTime) {
  Image im = test_image(16, 8);
  im.t_ns = 2'500'000'123;
  const auto msg = nlohmann::json::parse(haptel::view::camera_message(im, "camera"));
  EXPECT_EQ(msg["timestamp"]["sec"], 2);
  EXPECT_EQ(msg["timestamp"]["nsec"], 500'000'123);
  EXPECT_EQ(msg["frame_id"], "camera");
  EXPECT_EQ(msg["format"], "jpeg");
  EXPECT_EQ(decode(unbase64(msg["data"])).cols, 16);
}

TEST(CameraChannel, AMalformedFrameIsAnErrorNotACrash) {
  Image im = test_image(16, 8);
  im.rgb.resize(10);
  EXPECT_THROW(haptel::view::encode_jpeg(im), std::runtime_error);
}

TEST(CameraTrial, TheWristCameraIsRecordedOnCamera) {
  const fs::path dir = fs::temp_directory_path() / ("haptel_camera_trial_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string mcap = (dir / "trial.mcap").string();
  constexpr double kDurationS = 4.0, kRateHz = 10.0;
  ASSERT_EQ(run({HAPTEL_EXE, "run", std::string(HAPTEL_SOURCE_DIR) + "/assets/configs/default.yaml", "--out",
                 (dir / "out").string(), "--mcap", mcap, "--duration", "4", "--set", "backend.camera=true", "--set",
                 "backend.camera_rate_hz=10", "--fast", "-q"}),
            0);
  int frames = 0, width = 0, height = 0;
  double min_stddev = 1e9;
  int64_t last_t_ns = -1;
  bool ordered = true;
  std::string frame_id, format;
  const auto info = haptel::view::read_mcap(mcap, [&](const auto& channel, const haptel::view::McapMessage& m) {
    if (channel.topic != "/camera") return;
    const auto msg = nlohmann::json::parse(m.data);
    const int64_t t_ns =
        msg["timestamp"]["sec"].get<int64_t>() * 1'000'000'000 + msg["timestamp"]["nsec"].get<int64_t>();
    ordered = ordered && t_ns > last_t_ns;
    last_t_ns = t_ns;
    frame_id = msg["frame_id"];
    format = msg["format"];
    const cv::Mat bgr = decode(unbase64(msg["data"]));
    if (bgr.empty()) return;
    ++frames;
    width = bgr.cols;
    height = bgr.rows;
    cv::Scalar mean, stddev;
    cv::meanStdDev(bgr, mean, stddev);
    min_stddev = std::min(min_stddev, (stddev[0] + stddev[1] + stddev[2]) / 3.0);
  });
  EXPECT_TRUE(info.complete);
  ASSERT_EQ(info.channels.size(), 11u) << "the trial channels and /camera";
  // A fast run outpaces the camera (most frames are rendered after the loop has finished): the recording
  // still has every frame the camera rendered, which its video counts independently.
  cv::VideoCapture video((dir / "out" / "camera.avi").string());
  ASSERT_TRUE(video.isOpened());
  const auto rendered = static_cast<int>(video.get(cv::CAP_PROP_FRAME_COUNT));
  std::cout << "/camera: " << frames << " frames; the video has " << rendered << "\n";
  EXPECT_GE(rendered, static_cast<int>(kDurationS * kRateHz));
  EXPECT_LE(rendered, static_cast<int>(kDurationS * kRateHz) + 1);
  EXPECT_EQ(frames, rendered);
  EXPECT_EQ(width, 320);  // the backend's default camera_width x camera_height
  EXPECT_EQ(height, 240);
  EXPECT_GT(min_stddev, 5.0) << "every frame shows the scene, none is uniform";
  EXPECT_TRUE(ordered) << "frame times increase";
  EXPECT_EQ(frame_id, "camera");
  EXPECT_EQ(format, "jpeg");
  fs::remove_all(dir);
}

TEST(CameraTrial, ATrialWithoutACameraHasNoCameraChannel) {
  const fs::path dir = fs::temp_directory_path() / ("haptel_nocamera_trial_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string mcap = (dir / "trial.mcap").string();
  ASSERT_EQ(run({HAPTEL_EXE, "run", std::string(HAPTEL_SOURCE_DIR) + "/assets/configs/default.yaml", "--mcap", mcap,
                 "--duration", "0.5", "-q"}),
            0);
  const auto info = haptel::view::read_mcap(mcap);
  for (const auto& [id, channel] : info.channels) EXPECT_NE(channel.topic, "/camera");
  EXPECT_EQ(info.channels.size(), 10u);
  fs::remove_all(dir);
}
