// MP4/H.264 writing and reading with FFmpeg's libraries through their send/receive API.
// Every FFmpeg object is held by a unique_ptr whose deleter is its free function, so that
// it is freed on every path out, exceptions included.
#include "mrqp/sim/video.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdarg>
#include <mutex>
#include <new>
#include <string_view>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

namespace fs = std::filesystem;

// The last error FFmpeg logged on this thread, added to the message of the DataError thrown
// next (its error codes alone say little, e.g. "Invalid argument" for a bad x264 preset).
thread_local std::string lastLogMessage;

// Keeps FFmpeg quiet (it would print to stderr) but remembers its last error.
void logCallback(void* object, int level, const char* format, va_list args) {
  if (level > AV_LOG_ERROR) return;
  char line[1024];
  int printPrefix = 0;  // no "[libx264 @ 0x55d0...]": the address means nothing to a user
  av_log_format_line2(object, level, format, args, line, sizeof line, &printPrefix);
  std::string_view text(line);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.remove_suffix(1);
  }
  if (!text.empty()) lastLogMessage = text;
}

// Called on entry to each public function: installs the log callback once and forgets
// messages of earlier calls, so that an error names only its own causes.
void startFfmpegCall() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_callback(logCallback); });
  lastLogMessage.clear();
}

[[noreturn]] void fail(const fs::path& file, std::string_view what, int error) {
  char reason[AV_ERROR_MAX_STRING_SIZE];
  av_strerror(error, reason, sizeof reason);
  std::string message = fmt::format("{}: {}: {}", file.string(), what, reason);
  if (!lastLogMessage.empty() && lastLogMessage != reason) message += " (" + lastLogMessage + ")";
  throw DataError(message);
}

// "file:" makes FFmpeg take the name as a path even when it contains a colon ("a:b.mp4"
// would otherwise be protocol "a").
std::string ffmpegUrl(const fs::path& file) {
  return "file:" + file.string();
}

struct FreeCodecContext {
  void operator()(AVCodecContext* p) const { avcodec_free_context(&p); }
};
struct FreeFrame {
  void operator()(AVFrame* p) const { av_frame_free(&p); }
};
struct FreePacket {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FreeScaler {
  void operator()(SwsContext* p) const { sws_freeContext(p); }
};
struct CloseInput {
  void operator()(AVFormatContext* p) const { avformat_close_input(&p); }
};
struct CloseOutput {  // the muxer does not own its file (pb): close it first
  void operator()(AVFormatContext* p) const {
    avio_closep(&p->pb);
    avformat_free_context(p);
  }
};
using CodecContextPtr = std::unique_ptr<AVCodecContext, FreeCodecContext>;
using FramePtr = std::unique_ptr<AVFrame, FreeFrame>;
using PacketPtr = std::unique_ptr<AVPacket, FreePacket>;
using ScalerPtr = std::unique_ptr<SwsContext, FreeScaler>;
using InputPtr = std::unique_ptr<AVFormatContext, CloseInput>;
using OutputPtr = std::unique_ptr<AVFormatContext, CloseOutput>;

// An AVDictionary of options, freed with what FFmpeg left unused in it.
struct Dictionary {
  AVDictionary* entries = nullptr;
  Dictionary() = default;
  Dictionary(const Dictionary&) = delete;
  Dictionary& operator=(const Dictionary&) = delete;
  ~Dictionary() { av_dict_free(&entries); }
};

// FFmpeg's allocators return null only when out of memory.
template <class T>
T checkAllocated(T pointer) {
  if (!pointer) throw std::bad_alloc();
  return pointer;
}

FramePtr allocFrame() {
  return checkAllocated(FramePtr(av_frame_alloc()));
}
PacketPtr allocPacket() {
  return checkAllocated(PacketPtr(av_packet_alloc()));
}

// The writer's RGB -> YUV matrix: BT.709 limited range, what browsers assume for video; the
// stream is tagged with it too, so that no player has to guess.
const int* bt709() {
  return sws_getCoefficients(SWS_CS_ITU709);
}

// x264's presets. Checked here because x264 prints its own complaint about others to stderr.
constexpr std::array<std::string_view, 10> kPresets = {
    "ultrafast", "superfast", "veryfast", "faster",   "fast",
    "medium",    "slow",      "slower",   "veryslow", "placebo"};

void checkWriterArguments(const fs::path& file, int width, int height,
                          const VideoOptions& options) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw DataError(fmt::format("{}: the video size {}×{} must be positive and even (yuv420p)",
                                file.string(), width, height));
  }
  if (options.fps <= 0) {
    throw DataError(fmt::format("{}: fps {} must be positive", file.string(), options.fps));
  }
  if (options.crf < 0 || options.crf > 51) {
    throw DataError(fmt::format("{}: crf {} must be 0 to 51", file.string(), options.crf));
  }
  if (std::find(kPresets.begin(), kPresets.end(), options.preset) == kPresets.end()) {
    throw DataError(fmt::format("{}: unknown x264 preset '{}' (known: {})", file.string(),
                                options.preset, fmt::join(kPresets, ", ")));
  }
  if (options.threads < 0) {
    throw DataError(fmt::format("{}: threads {} must be 0 (automatic) or more", file.string(),
                                options.threads));
  }
}

}  // namespace

struct VideoWriter::Impl {
  fs::path file;
  int width = 0, height = 0;
  OutputPtr muxer;
  AVStream* stream = nullptr;  // owned by muxer
  CodecContextPtr encoder;
  ScalerPtr scaler;
  FramePtr yuv;
  PacketPtr packet;
  int frames = 0;
  bool closed = false;

  Impl(const fs::path& f, int w, int h, const VideoOptions& options);
  // A destructor must not throw: close() is where errors are reported.
  ~Impl() {
    try {
      finish();
    } catch (...) {
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void openEncoder(const VideoOptions& options);
  void openFile();
  void write(const Image& frame);
  void encode(const AVFrame* frame, std::string_view what);
  void finish();
};

VideoWriter::Impl::Impl(const fs::path& f, int w, int h, const VideoOptions& options)
    : file(f), width(w), height(h) {
  checkWriterArguments(file, width, height, options);
  AVFormatContext* raw = nullptr;
  // The URL is kept: +faststart reopens the file by it to move the index to the front.
  int error = avformat_alloc_output_context2(&raw, nullptr, "mp4", ffmpegUrl(file).c_str());
  if (error < 0) fail(file, "cannot create an MP4 muxer", error);
  muxer.reset(raw);
  openEncoder(options);
  stream = checkAllocated(avformat_new_stream(muxer.get(), nullptr));
  error = avcodec_parameters_from_context(stream->codecpar, encoder.get());
  if (error < 0) fail(file, "cannot set up the video stream", error);
  stream->time_base = encoder->time_base;  // a hint: the muxer may choose a finer one
  stream->avg_frame_rate = encoder->framerate;
  openFile();

  scaler.reset(
      checkAllocated(sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height,
                                    AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr)));
  sws_setColorspaceDetails(scaler.get(), bt709(), 1, bt709(), 0, 0, 1 << 16, 1 << 16);
  yuv = allocFrame();
  yuv->format = AV_PIX_FMT_YUV420P;
  yuv->width = width;
  yuv->height = height;
  error = av_frame_get_buffer(yuv.get(), 0);
  if (error < 0) fail(file, "cannot allocate a frame", error);
  packet = allocPacket();
}

void VideoWriter::Impl::openEncoder(const VideoOptions& options) {
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw DataError(file.string() + ": this FFmpeg has no libx264 encoder");
  encoder.reset(checkAllocated(avcodec_alloc_context3(codec)));
  encoder->width = width;
  encoder->height = height;
  encoder->pix_fmt = AV_PIX_FMT_YUV420P;  // the only 4:2:0 8-bit format browsers all play
  encoder->time_base = AVRational{1, options.fps};
  encoder->framerate = AVRational{options.fps, 1};
  encoder->thread_count = options.threads;
  encoder->colorspace = AVCOL_SPC_BT709;
  encoder->color_primaries = AVCOL_PRI_BT709;
  encoder->color_trc = AVCOL_TRC_BT709;
  encoder->color_range = AVCOL_RANGE_MPEG;
  // MP4 keeps SPS/PPS in its header (avcC) rather than in the stream.
  if (muxer->oformat->flags & AVFMT_GLOBALHEADER) encoder->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  Dictionary settings;
  av_dict_set(&settings.entries, "preset", options.preset.c_str(), 0);
  av_dict_set_int(&settings.entries, "crf", options.crf, 0);
  const int error = avcodec_open2(encoder.get(), codec, &settings.entries);
  if (error < 0) {
    fail(file,
         fmt::format("cannot open the H.264 encoder (preset '{}', crf {})", options.preset,
                     options.crf),
         error);
  }
}

void VideoWriter::Impl::openFile() {
  int error = avio_open(&muxer->pb, ffmpegUrl(file).c_str(), AVIO_FLAG_WRITE);
  if (error < 0) fail(file, "cannot open for writing", error);
  Dictionary settings;
  // The index (moov) moves to the front at close, so that a browser plays while loading.
  av_dict_set(&settings.entries, "movflags", "+faststart", 0);
  error = avformat_write_header(muxer.get(), &settings.entries);
  if (error < 0) fail(file, "cannot write the MP4 header", error);
}

void VideoWriter::Impl::write(const Image& frame) {
  if (closed) {
    throw DataError(
        fmt::format("{}: cannot write frame {}: the video is closed", file.string(), frames));
  }
  if (frame.width != width || frame.height != height) {
    throw DataError(fmt::format("{}: frame {} is {}×{}, the video is {}×{}", file.string(), frames,
                                frame.width, frame.height, width, height));
  }
  const std::size_t bytes = static_cast<std::size_t>(width) * height * 4;
  if (frame.rgba.size() != bytes) {
    throw DataError(fmt::format("{}: frame {} has {} bytes, {}×{} RGBA needs {}", file.string(),
                                frames, frame.rgba.size(), width, height, bytes));
  }
  // The encoder may still hold the previous picture: get a buffer of our own.
  const int error = av_frame_make_writable(yuv.get());
  if (error < 0) fail(file, fmt::format("cannot encode frame {}", frames), error);
  const std::uint8_t* const source[1] = {frame.rgba.data()};
  const int sourceStride[1] = {4 * width};
  sws_scale(scaler.get(), source, sourceStride, 0, height, yuv->data, yuv->linesize);
  yuv->pts = frames;
  encode(yuv.get(), fmt::format("cannot encode frame {}", frames));
  ++frames;
}

// Sends `frame` (nullptr: the end, which flushes the delayed frames) and writes every packet
// the encoder has ready.
void VideoWriter::Impl::encode(const AVFrame* frame, std::string_view what) {
  int error = avcodec_send_frame(encoder.get(), frame);
  if (error < 0) fail(file, what, error);
  for (;;) {
    error = avcodec_receive_packet(encoder.get(), packet.get());
    if (error == AVERROR(EAGAIN) || error == AVERROR_EOF) return;
    if (error < 0) fail(file, what, error);
    av_packet_rescale_ts(packet.get(), encoder->time_base, stream->time_base);
    packet->stream_index = stream->index;
    error = av_interleaved_write_frame(muxer.get(), packet.get());  // unrefs the packet
    if (error < 0) fail(file, "cannot write", error);
  }
}

void VideoWriter::Impl::finish() {
  if (closed) return;
  closed = true;  // first: a failure below is reported once, not again by the destructor
  encode(nullptr, "cannot flush the encoder");
  int error = av_write_trailer(muxer.get());
  if (error < 0) fail(file, "cannot finish the MP4 file", error);
  error = avio_closep(&muxer->pb);
  if (error < 0) fail(file, "cannot close", error);
}

VideoWriter::VideoWriter(const fs::path& file, int width, int height, const VideoOptions& options) {
  startFfmpegCall();
  impl_ = std::make_unique<Impl>(file, width, height, options);
}

VideoWriter::~VideoWriter() = default;
VideoWriter::VideoWriter(VideoWriter&& other) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&& other) noexcept = default;

void VideoWriter::write(const Image& frame) {
  if (!impl_) throw DataError("VideoWriter::write: this writer was moved from");
  startFfmpegCall();
  impl_->write(frame);
}

void VideoWriter::close() {
  if (!impl_) return;
  startFfmpegCall();
  impl_->finish();
}

int VideoWriter::frames() const {
  return impl_ ? impl_->frames : 0;
}

namespace {

// The first video stream of a file, decoded frame after frame.
class Decoder {
 public:
  explicit Decoder(const fs::path& file);
  /// The next frame (valid until the next call), or nullptr after the last.
  const AVFrame* next();
  const AVStream& stream() const { return *demuxer_->streams[streamIndex_]; }
  const fs::path& file() const { return file_; }

 private:
  void openDecoder(const AVCodec* codec);
  void feed();

  fs::path file_;
  InputPtr demuxer_;
  CodecContextPtr decoder_;
  PacketPtr packet_;
  FramePtr frame_;
  int streamIndex_ = -1;
  int decoded_ = 0;  // frames returned so far, to say where decoding failed
};

Decoder::Decoder(const fs::path& file) : file_(file) {
  AVFormatContext* raw = nullptr;
  int error = avformat_open_input(&raw, ffmpegUrl(file).c_str(), nullptr, nullptr);
  if (error < 0) {  // avformat_open_input freed what it allocated
    fail(file_, error == AVERROR_INVALIDDATA ? "not a video file" : "cannot open for reading",
         error);
  }
  demuxer_.reset(raw);
  error = avformat_find_stream_info(demuxer_.get(), nullptr);
  if (error < 0) fail(file_, "cannot read its streams", error);
  const AVCodec* codec = nullptr;
  streamIndex_ = av_find_best_stream(demuxer_.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (streamIndex_ == AVERROR_STREAM_NOT_FOUND) {
    throw DataError(file_.string() + ": not a video file: it has no video stream");
  }
  if (streamIndex_ < 0) fail(file_, "cannot decode its video", streamIndex_);
  openDecoder(codec);
  packet_ = allocPacket();
  frame_ = allocFrame();
}

void Decoder::openDecoder(const AVCodec* codec) {
  decoder_.reset(checkAllocated(avcodec_alloc_context3(codec)));
  int error = avcodec_parameters_to_context(decoder_.get(), stream().codecpar);
  if (error < 0) fail(file_, "cannot set up the decoder", error);
  error = avcodec_open2(decoder_.get(), codec, nullptr);
  if (error < 0) {
    fail(file_, fmt::format("cannot open the {} decoder", avcodec_get_name(codec->id)), error);
  }
}

const AVFrame* Decoder::next() {
  for (;;) {
    const int error = avcodec_receive_frame(decoder_.get(), frame_.get());
    if (error >= 0) {
      ++decoded_;
      return frame_.get();
    }
    if (error == AVERROR_EOF) return nullptr;
    if (error != AVERROR(EAGAIN))
      fail(file_, fmt::format("cannot decode frame {}", decoded_), error);
    feed();
  }
}

// Gives the decoder the next packet of our stream, or the end of the stream.
void Decoder::feed() {
  for (;;) {
    int error = av_read_frame(demuxer_.get(), packet_.get());
    if (error == AVERROR_EOF) {
      avcodec_send_packet(decoder_.get(), nullptr);  // starts draining the delayed frames
      return;
    }
    if (error < 0) fail(file_, fmt::format("cannot read frame {}", decoded_), error);
    const bool ours = packet_->stream_index == streamIndex_;
    if (ours) error = avcodec_send_packet(decoder_.get(), packet_.get());
    av_packet_unref(packet_.get());
    if (ours && error < 0) fail(file_, fmt::format("cannot decode frame {}", decoded_), error);
    if (ours) return;
  }
}

// Converts decoded frames of any pixel format to RGBA.
class RgbaConverter {
 public:
  explicit RgbaConverter(const fs::path& file) : file_(file) {}
  Image convert(const AVFrame& frame);

 private:
  fs::path file_;
  ScalerPtr scaler_;
};

Image RgbaConverter::convert(const AVFrame& frame) {
  const auto format = static_cast<AVPixelFormat>(frame.format);
  scaler_.reset(sws_getCachedContext(scaler_.release(), frame.width, frame.height, format,
                                     frame.width, frame.height, AV_PIX_FMT_RGBA, SWS_BILINEAR,
                                     nullptr, nullptr, nullptr));
  if (!scaler_) {
    const char* name = av_get_pix_fmt_name(format);
    throw DataError(fmt::format("{}: cannot convert {}×{} {} frames to RGBA", file_.string(),
                                frame.width, frame.height, name ? name : "unknown"));
  }
  // The matrix the stream is tagged with (SWS_CS_* follow AVColorSpace; untagged: BT.601).
  const int* matrix = sws_getCoefficients(frame.colorspace);
  sws_setColorspaceDetails(scaler_.get(), matrix, frame.color_range == AVCOL_RANGE_JPEG, matrix, 1,
                           0, 1 << 16, 1 << 16);
  Image image;
  image.width = frame.width;
  image.height = frame.height;
  image.rgba.resize(static_cast<std::size_t>(frame.width) * frame.height * 4);
  std::uint8_t* const target[1] = {image.rgba.data()};
  const int targetStride[1] = {4 * frame.width};
  sws_scale(scaler_.get(), frame.data, frame.linesize, 0, frame.height, target, targetStride);
  return image;
}

}  // namespace

VideoInfo probeVideo(const fs::path& file) {
  startFfmpegCall();
  Decoder decoder(file);
  const AVStream& stream = decoder.stream();
  VideoInfo info;
  info.width = stream.codecpar->width;
  info.height = stream.codecpar->height;
  info.codec = avcodec_get_name(stream.codecpar->codec_id);
  const AVRational rate =
      stream.avg_frame_rate.num > 0 ? stream.avg_frame_rate : stream.r_frame_rate;
  info.fps = rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0.0;
  while (decoder.next()) ++info.frames;
  return info;
}

std::vector<Image> readVideoFrames(const fs::path& file, int maxFrames) {
  startFfmpegCall();
  if (maxFrames < 0) {
    throw DataError(fmt::format("{}: cannot read {} frames", file.string(), maxFrames));
  }
  Decoder decoder(file);
  RgbaConverter converter(file);
  std::vector<Image> frames;
  while (static_cast<int>(frames.size()) < maxFrames) {
    const AVFrame* frame = decoder.next();
    if (!frame) break;
    frames.push_back(converter.convert(*frame));
  }
  return frames;
}

}  // namespace mrqp
