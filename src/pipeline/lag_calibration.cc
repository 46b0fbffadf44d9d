#include "pipeline/lag_calibration.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace gesture::pipeline {

std::vector<animation::ClipPtr> JobClips(const animation::Library& library, Emotion emotion,
                                         const std::vector<text::WordOverride>& overrides) {
  auto wanted = [&](const animation::ClipPtr& clip) {
    if (clip == library.idle()) return false;
    for (const animation::IntensityBin& bin : library.bins()) {
      const std::vector<animation::ClipPtr>& clips = library.ClipsFor(emotion, bin.name);
      if (std::find(clips.begin(), clips.end(), clip) != clips.end()) return true;
    }
    for (const text::WordOverride& o : overrides) {
      if (!o.clip.empty() && o.clip == clip->name()) return true;
    }
    return false;
  };
  std::vector<animation::ClipPtr> out;
  for (const animation::ClipPtr& clip : library.all_clips()) {
    if (wanted(clip)) out.push_back(clip);
  }
  return out;
}

std::vector<double> MeasureClipLags(const sim::SimModel& model, const std::vector<animation::ClipPtr>& clips,
                                    const LagCalibrationParams& params) {
  std::vector<double> lag(clips.size(), 0.0);
  std::vector<std::exception_ptr> error(clips.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < clips.size(); i = next++) {
      try {
        lag[i] = check::MeasureClipStrokeLag(model, *clips[i], params.calibration);
      } catch (...) {
        error[i] = std::current_exception();
      }
    }
  };
  const size_t helpers = std::min(clips.size(), static_cast<size_t>(std::max(1, params.threads))) -
                         (clips.empty() ? 0 : 1);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < helpers; ++t) threads.emplace_back(work);
  work();  // this thread takes its share
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : error) {
    if (e) std::rethrow_exception(e);
  }
  return lag;
}

std::map<std::string, double> CalibrateJobClips(const sim::SimModel& model, const animation::Library& library,
                                                Emotion emotion, const std::vector<text::WordOverride>& overrides,
                                                const LagCalibrationParams& params) {
  const std::vector<animation::ClipPtr> clips = JobClips(library, emotion, overrides);
  const std::vector<double> lag = MeasureClipLags(model, clips, params);
  std::map<std::string, double> out;
  for (size_t i = 0; i < clips.size(); ++i) out[clips[i]->name()] = lag[i];
  return out;
}

}  // namespace gesture::pipeline
