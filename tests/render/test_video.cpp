// Video tests: MP4/H.264 files of a known pattern written, probed and decoded back, errors on
// bad sizes, paths and files (a DataError naming them, never a crash), and determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>

#include "mrqp/error.hpp"
#include "mrqp/sim/renderer.hpp"
#include "mrqp/sim/video.hpp"

namespace mrqp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr int kFrames = 30;
// H.264 at crf 18 moves a few pixels by more than this on the square's edges (chroma is
// subsampled)...
constexpr int kChannelThreshold = 24;
// ...and at most this fraction of them (measured: below 0.001). The square one frame away
// differs in 0.9 % of the pixels, 15 frames away in 4 %.
constexpr double kMaxFractionDiffering = 0.005;

// A gradient with an 80-pixel square moving 12 px right, 6 px down per frame, changing colour.
Image patternFrame(int index, int width = kWidth, int height = kHeight) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  const int x0 = 40 + 12 * index, y0 = 60 + 6 * index, side = 80;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &image.rgba[4 * (static_cast<std::size_t>(y) * width + x)];
      const bool square = x >= x0 && x < x0 + side && y >= y0 && y < y0 + side;
      p[0] = static_cast<std::uint8_t>(square ? 230 : x * 255 / (width - 1));
      p[1] = static_cast<std::uint8_t>(square ? 40 + 6 * index : y * 255 / (height - 1));
      p[2] = static_cast<std::uint8_t>(square ? 60 : 128);
      p[3] = 255;
    }
  }
  return image;
}

const std::vector<Image>& sourceFrames() {
  static const std::vector<Image> frames = [] {
    std::vector<Image> all;
    for (int i = 0; i < kFrames; ++i) all.push_back(patternFrame(i));
    return all;
  }();
  return frames;
}

void writeVideo(const fs::path& file, const VideoOptions& options = {}) {
  VideoWriter writer(file, kWidth, kHeight, options);
  for (const Image& frame : sourceFrames()) writer.write(frame);
  writer.close();
}

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

// The message of the DataError `action` throws (a failure when it throws none).
template <class Action>
std::string dataErrorOf(Action&& action) {
  try {
    action();
  } catch (const DataError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no DataError thrown";
  return {};
}

class VideoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("mrqp_video_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

TEST_F(VideoTest, WrittenVideoProbesAsWritten) {
  const fs::path file = dir_ / "pattern.mp4";
  VideoWriter writer(file, kWidth, kHeight);
  for (const Image& frame : sourceFrames()) writer.write(frame);
  EXPECT_EQ(writer.frames(), kFrames);
  writer.close();

  const VideoInfo info = probeVideo(file);
  EXPECT_EQ(info.frames, kFrames);
  EXPECT_EQ(info.width, kWidth);
  EXPECT_EQ(info.height, kHeight);
  EXPECT_DOUBLE_EQ(info.fps, 25.0);
  EXPECT_EQ(info.codec, "h264");
}

TEST_F(VideoTest, DecodedFramesMatchTheirSourcesAndNotOthers) {
  const fs::path file = dir_ / "pattern.mp4";
  writeVideo(file);
  const std::vector<Image> decoded = readVideoFrames(file, kFrames);
  ASSERT_EQ(decoded.size(), static_cast<std::size_t>(kFrames));
  // Every frame, in order: the last ones come out of the encoder only when it is flushed.
  for (int i = 0; i < kFrames; ++i) {
    const ImageDiff diff = compareImages(sourceFrames()[i], decoded[i], kChannelThreshold);
    EXPECT_LT(diff.fractionDiffering, kMaxFractionDiffering) << "frame " << i;
  }
  // The comparison can fail: another frame of the same video does not pass for frame 0.
  EXPECT_GT(compareImages(sourceFrames()[15], decoded[0], kChannelThreshold).fractionDiffering,
            kMaxFractionDiffering);
  EXPECT_GT(compareImages(sourceFrames()[1], decoded[0], kChannelThreshold).fractionDiffering,
            kMaxFractionDiffering);
}

TEST_F(VideoTest, ReadsAtMostTheFramesAskedFor) {
  const fs::path file = dir_ / "pattern.mp4";
  writeVideo(file);
  EXPECT_EQ(readVideoFrames(file, 3).size(), 3u);
  EXPECT_TRUE(readVideoFrames(file, 0).empty());
  EXPECT_EQ(readVideoFrames(file, 1000).size(), static_cast<std::size_t>(kFrames));
  EXPECT_THAT(dataErrorOf([&] { readVideoFrames(file, -1); }), HasSubstr("-1"));
}

// +faststart: the index (moov) precedes the frames (mdat), so a browser plays while loading.
TEST_F(VideoTest, IndexComesBeforeTheFrames) {
  const fs::path file = dir_ / "pattern.mp4";
  writeVideo(file);
  const std::string bytes = readBytes(file);
  const auto moov = bytes.find("moov");
  const auto mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);
}

TEST_F(VideoTest, OddOrEmptySizesThrowNamingTheSize) {
  const fs::path file = dir_ / "bad.mp4";
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, 641, 480); }), HasSubstr("641×480"));
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, 640, 481); }), HasSubstr("640×481"));
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, 0, 480); }), HasSubstr("0×480"));
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, 0, 0); }), HasSubstr("0×0"));
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, -2, 480); }), HasSubstr("-2×480"));
  EXPECT_FALSE(fs::exists(file));  // checked before anything is created
}

TEST_F(VideoTest, BadOptionsThrowNamingThem) {
  const fs::path file = dir_ / "bad.mp4";
  VideoOptions preset;
  preset.preset = "warpspeed";
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, kWidth, kHeight, preset); }),
              HasSubstr("preset 'warpspeed'"));
  VideoOptions fps;
  fps.fps = 0;
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, kWidth, kHeight, fps); }),
              HasSubstr("fps 0"));
  VideoOptions crf;
  crf.crf = 60;
  EXPECT_THAT(dataErrorOf([&] { VideoWriter writer(file, kWidth, kHeight, crf); }),
              HasSubstr("crf 60"));
}

TEST_F(VideoTest, FrameOfAnotherSizeThrowsAndTheWriterGoesOn) {
  const fs::path file = dir_ / "sizes.mp4";
  VideoWriter writer(file, kWidth, kHeight);
  writer.write(patternFrame(0));
  EXPECT_THAT(dataErrorOf([&] { writer.write(patternFrame(1, 320, 240)); }),
              HasSubstr("frame 1 is 320×240, the video is 640×480"));
  Image truncated = patternFrame(1);
  truncated.rgba.resize(truncated.rgba.size() / 2);
  EXPECT_THAT(dataErrorOf([&] { writer.write(truncated); }), HasSubstr("bytes"));
  writer.write(patternFrame(1));
  writer.close();
  EXPECT_EQ(probeVideo(file).frames, 2);
}

TEST_F(VideoTest, MissingFolderThrowsNamingTheFile) {
  const fs::path file = dir_ / "no_such_folder" / "video.mp4";
  const std::string message = dataErrorOf([&] { VideoWriter writer(file, kWidth, kHeight); });
  EXPECT_THAT(message, HasSubstr(file.string()));
  EXPECT_THAT(message, HasSubstr("cannot open for writing"));
}

TEST_F(VideoTest, ReadingMissingOrNonVideoFilesThrowsNamingThem) {
  const fs::path missing = dir_ / "missing.mp4";
  EXPECT_THAT(dataErrorOf([&] { probeVideo(missing); }), HasSubstr(missing.string()));
  for (const char* name : {"notes.mp4", "notes.txt", "empty.mp4"}) {
    const fs::path file = dir_ / name;
    writeBytes(file, std::string(name) == "empty.mp4" ? "" : "These are notes, not a video.\n");
    EXPECT_THAT(dataErrorOf([&] { probeVideo(file); }), HasSubstr(file.string())) << name;
    EXPECT_THAT(dataErrorOf([&] { readVideoFrames(file, 5); }), HasSubstr(file.string())) << name;
  }
}

TEST_F(VideoTest, TruncatedVideoThrowsOrGivesFewerFrames) {
  const fs::path file = dir_ / "pattern.mp4";
  writeVideo(file);
  const std::string bytes = readBytes(file);
  for (const std::size_t size : {bytes.size() / 2, bytes.size() / 10, std::size_t{100}}) {
    const fs::path cut = dir_ / ("cut_" + std::to_string(size) + ".mp4");
    writeBytes(cut, bytes.substr(0, size));
    try {
      EXPECT_LT(probeVideo(cut).frames, kFrames) << size << " bytes";
      EXPECT_LT(readVideoFrames(cut, kFrames).size(), static_cast<std::size_t>(kFrames));
    } catch (const DataError& e) {
      EXPECT_THAT(e.what(), HasSubstr(cut.string()));
    }
  }
}

TEST_F(VideoTest, CloseTwiceIsFineAndWritingAfterCloseThrows) {
  const fs::path file = dir_ / "closed.mp4";
  VideoWriter writer(file, kWidth, kHeight);
  writer.write(patternFrame(0));
  writer.close();
  writer.close();
  EXPECT_EQ(writer.frames(), 1);
  EXPECT_THAT(dataErrorOf([&] { writer.write(patternFrame(1)); }), HasSubstr("closed"));
  EXPECT_EQ(probeVideo(file).frames, 1);
}

TEST_F(VideoTest, DestructorFinishesTheFile) {
  const fs::path file = dir_ / "unclosed.mp4";
  {
    VideoWriter writer(file, kWidth, kHeight);
    for (int i = 0; i < 5; ++i) writer.write(sourceFrames()[i]);
  }
  EXPECT_EQ(probeVideo(file).frames, 5);
}

TEST_F(VideoTest, MovedWriterKeepsWriting) {
  const fs::path file = dir_ / "moved.mp4";
  VideoWriter first(file, kWidth, kHeight);
  first.write(patternFrame(0));
  VideoWriter second = std::move(first);
  second.write(patternFrame(1));
  second.close();
  EXPECT_EQ(probeVideo(file).frames, 2);
}

TEST_F(VideoTest, SameFramesGiveByteIdenticalFiles) {
  VideoOptions options;
  options.threads = 1;
  writeVideo(dir_ / "a.mp4", options);
  writeVideo(dir_ / "b.mp4", options);
  const std::string a = readBytes(dir_ / "a.mp4");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == readBytes(dir_ / "b.mp4"));
}

}  // namespace
}  // namespace mrqp
