// Video (YAML `video:`, `mrqp run --video`): the whole run rendered offscreen as the snapshots
// are — contact forces as arrows, the CoM over its support, optionally the human's
// demonstration as a skeleton beside the robot — with a caption (time, demonstration time,
// FSM state), encoded as H.264 into <out>/video.mp4. Frame k shows the state at the first
// tick ending at or after k / fps, so frame 0 is the state the snapshot at t = 0 shows.
//
// The run's thread only gathers what a frame shows (poses, forces, caption); rendering and
// encoding happen on a thread of their own, a few frames behind, so that a video costs the
// run little on a machine with a second core. No frame is dropped: when the encoder falls
// behind, the run waits for it.

#include <fmt/format.h>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "mrqp/fsm/retargeting_fsm.hpp"
#include "mrqp/sim/caption.hpp"
#include "mrqp/sim/video.hpp"
#include "observers.hpp"

namespace mrqp::observers {
namespace {

/// What one frame shows.
struct FrameJob {
  Scene scene;
  Camera camera;
  std::vector<std::string> caption;
};

/// Renders and encodes frames on its own thread, in order. Errors stop it; the run's thread
/// reads them from error().
class FramePipeline {
 public:
  FramePipeline(VideoWriter writer, const RendererOptions& options, int captionScale)
      : writer_(std::move(writer)),
        options_(options),
        captionScale_(captionScale),
        thread_([this] { loop(); }) {}

  ~FramePipeline() { finish(); }

  /// Queues a frame; waits while kDepth frames are queued.
  void push(FrameJob job) {
    std::unique_lock lock(mutex_);
    space_.wait(lock, [this] { return queue_.size() < kDepth || !error_.empty(); });
    if (!error_.empty()) return;
    queue_.push_back(std::move(job));
    ready_.notify_one();
  }

  /// Encodes what is queued, closes the file and stops the thread. Returns the error, if any.
  std::string finish() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    ready_.notify_one();
    if (thread_.joinable()) thread_.join();
    return error_;
  }

  std::string error() {
    std::lock_guard lock(mutex_);
    return error_;
  }
  int frames() const { return writer_.frames(); }

 private:
  static constexpr std::size_t kDepth = 4;

  void loop() {
    try {
      Renderer renderer(options_);  // its GL context belongs to this thread
      while (std::optional<FrameJob> job = next()) {
        Image image = renderer.render(job->scene, job->camera);
        if (!job->caption.empty()) drawCaption(image, job->caption, captionScale_);
        writer_.write(image);
      }
      writer_.close();
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      error_ = e.what();
      queue_.clear();
      space_.notify_all();
    }
  }

  std::optional<FrameJob> next() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return !queue_.empty() || done_; });
    if (queue_.empty()) return std::nullopt;
    FrameJob job = std::move(queue_.front());
    queue_.pop_front();
    space_.notify_one();
    return job;
  }

  VideoWriter writer_;
  RendererOptions options_;
  int captionScale_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<FrameJob> queue_;
  bool done_ = false;
  std::string error_;
  std::thread thread_;  // last: started once everything above exists
};

class Video final : public RunObserver {
 public:
  void begin(Run& run) override {
    const VideoSettings& set = run.scenario().video();
    if (!set.enabled || run.options().out.empty()) return;
    file_ = run.options().out / "video.mp4";
    RendererOptions options;
    options.samples = set.antialias ? 4 : 1;
    options.shadows = set.shadows;
    try {
      pipeline_ = std::make_unique<FramePipeline>(
          VideoWriter(file_, set.width, set.height, VideoOptions{.fps = set.fps, .crf = set.crf}),
          options, set.width >= 960 ? 3 : 2);
    } catch (const Error& e) {
      fail(run, e.what());
      return;
    }
    const Eigen::VectorXd& q = run.simQ();
    base0_ = run.robotModel().hasFloatingBase() ? Eigen::Vector3d(q[0], q[1], 0.0)
                                                : Eigen::Vector3d::Zero();
  }

  void afterStep(Run& run) override {
    if (!pipeline_) return;
    const double period = 1.0 / run.scenario().video().fps;
    if (run.endTime() + 1e-9 < frame_ * period) return;
    if (const std::string e = pipeline_->error(); !e.empty()) return fail(run, e);
    pipeline_->push(job(run));
    // One frame per tick: a controller slower than the video repeats no frame, it skips.
    while (frame_ * period <= run.endTime() + 1e-9) ++frame_;
  }

  void end(Run& run, RunSummary& summary) override {
    if (!pipeline_) return;
    if (const std::string e = pipeline_->finish(); !e.empty()) return fail(run, e);
    summary.video = file_.string();
    summary.events.push_back(fmt::format("video: {} frames at {} fps in {}", pipeline_->frames(),
                                         run.scenario().video().fps, file_.string()));
    pipeline_.reset();
  }

 private:
  // A video that cannot be written ends the video, not the run, and says so.
  void fail(Run& run, const std::string& why) {
    run.summary().events.push_back("video not written: " + why);
    pipeline_.reset();
  }

  Camera camera(Run& run) const {
    const VideoSettings& set = run.scenario().video();
    Camera cam = snapshotCamera(run.scenario().snapshots(), set.width, set.height);
    if (set.camera == "follow" && run.robotModel().hasFloatingBase()) {
      const Eigen::Vector3d shift = Eigen::Vector3d(run.simQ()[0], run.simQ()[1], 0.0) - base0_;
      cam.eye += shift;
      cam.target += shift;
    }
    return cam;
  }

  // The human's segments as a skeleton, where the demonstration puts them plus the offset.
  static void addGhost(Run& run, Scene& scene) {
    const RetargetingFsm* fsm = run.fsm();
    if (!fsm) return;
    const HumanFrame& h = fsm->humanFrame();
    const Eigen::Vector3d offset = run.scenario().video().ghostOffset;
    for (Segment s : allSegments()) {
      const std::optional<Segment> parent = segmentParent(s);
      if (!parent || !h.has(s) || !h.has(*parent)) continue;
      scene.segments.push_back(
          {h.pose(*parent).translation() + offset, h.pose(s).translation() + offset});
    }
  }

  FrameJob job(Run& run) const {
    const VideoSettings& set = run.scenario().video();
    FrameJob job{simulatedScene(run, set.forces, run.scenario().snapshots().com), camera(run), {}};
    if (set.ghost) addGhost(run, job.scene);
    if (!set.caption) return job;
    job.caption.push_back(fmt::format("t {:6.2f} s", run.endTime()));
    if (const RetargetingFsm* fsm = run.fsm()) {
      job.caption.back() +=
          fmt::format("   demo {:5.2f} / {:.2f} s", fsm->demoTime(), fsm->demoDuration());
      job.caption.push_back(fsm->state());
    }
    return job;
  }

  std::filesystem::path file_;
  std::unique_ptr<FramePipeline> pipeline_;
  Eigen::Vector3d base0_ = Eigen::Vector3d::Zero();
  long frame_ = 0;
};

}  // namespace

std::unique_ptr<RunObserver> makeVideo() {
  return std::make_unique<Video>();
}

}  // namespace mrqp::observers
