#pragma once
/// @file
/// MP4 videos of rendered frames (H.264 by libx264, yuv420p, BT.709, moov at the front, so
/// that browsers play them as they load), and reading a video back (for tests). Errors are
/// DataError naming the file and FFmpeg's reason. FFmpeg's own log output is silenced.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/sim/renderer.hpp"

namespace mrqp {

/// How a VideoWriter encodes.
struct VideoOptions {
  int fps = 25;  ///< Frames per second (positive).
  /// x264 constant rate factor, 0 (lossless) to 51 (worst); 18 is visually lossless.
  int crf = 18;
  /// x264 speed against size: ultrafast, superfast, veryfast, faster, fast, medium, slow, ...
  std::string preset = "veryfast";
  /// Encoder threads, 0 = automatic. 1 makes the same frames give byte-identical files.
  int threads = 1;
};

/// Writes RGBA frames of one size into an MP4 file (H.264, yuv420p). Not thread-safe.
class VideoWriter {
 public:
  /// Creates `file` (its folder must exist). `width` and `height` must be positive and even
  /// (yuv420p halves them). Throws DataError naming the file, the size or the bad option.
  VideoWriter(const std::filesystem::path& file, int width, int height,
              const VideoOptions& options = {});
  /// Calls close(), ignoring its errors: call close() yourself to see them.
  ~VideoWriter();
  VideoWriter(VideoWriter&& other) noexcept;
  /// Closes this writer's video (ignoring errors), then takes over `other`'s.
  VideoWriter& operator=(VideoWriter&& other) noexcept;
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Encodes one frame. Throws DataError when its size differs from the video's, when the
  /// writer is closed, or when encoding or writing fails.
  void write(const Image& frame);
  /// Flushes the encoder and finishes the file. Later calls do nothing. Throws DataError
  /// when the file cannot be finished (the writer is closed all the same).
  void close();
  /// Number of frames written so far.
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What probeVideo() found in a video file.
struct VideoInfo {
  int width = 0;
  int height = 0;
  int frames = 0;     ///< Counted by decoding every frame (containers' counts can be wrong).
  double fps = 0;     ///< The stream's average frame rate (0 when the file does not say).
  std::string codec;  ///< FFmpeg's codec name, e.g. "h264".
};

/// Describes the first video stream of `file`, decoding all of it. Throws DataError naming
/// the file when it cannot be read, is not a video, or cannot be decoded.
VideoInfo probeVideo(const std::filesystem::path& file);

/// Decodes the first `maxFrames` frames of `file` (fewer when the video is shorter) to RGBA.
/// Throws DataError like probeVideo(), or when `maxFrames` is negative.
std::vector<Image> readVideoFrames(const std::filesystem::path& file, int maxFrames);

}  // namespace mrqp
