// The actuator lag calibration a job needs (docs/scheduling.md), and only that: the scheduler looks up the lag of
// the clip it chooses for each placed word, and it chooses among the job emotion's clips (every bin, every
// variant) and the clips a force mark names (clip=). Those are measured, each alone in the simulation as
// check::CalibrateStrokeLag does, on up to `threads` threads; the map has the same value for each of them as the
// whole library's calibration, so the timeline is the same (tested), for about a sixth of the simulation.
//
//   schedule_params.stroke_lag_ms = CalibrateJobClips(model, library, job.emotion, prepared.overrides);
#pragma once

#include <map>
#include <string>
#include <vector>

#include "animation/library.h"
#include "check/calibrate.h"
#include "core/emotion.h"
#include "sim/sim.h"
#include "text/markup.h"

namespace gesture::pipeline {

// The clips BuildTimeline can choose for this emotion and these marks, in library order, without the idle clip.
std::vector<animation::ClipPtr> JobClips(const animation::Library& library, Emotion emotion,
                                         const std::vector<text::WordOverride>& overrides);

struct LagCalibrationParams {
  check::CalibrationParams calibration;
  int threads = 2;  // simulations at once (each clip on one thread; the results do not depend on it)
};

// Each clip's lag (ms, in clip order), measured alone on up to params.threads threads. Throws what
// check::MeasureClipStrokeLag throws (the first, in clip order).
std::vector<double> MeasureClipLags(const sim::SimModel& model, const std::vector<animation::ClipPtr>& clips,
                                    const LagCalibrationParams& params = {});

// JobClips measured by MeasureClipLags, by clip name. Throws what MeasureClipLags throws.
std::map<std::string, double> CalibrateJobClips(const sim::SimModel& model, const animation::Library& library,
                                                Emotion emotion, const std::vector<text::WordOverride>& overrides,
                                                const LagCalibrationParams& params = {});

}  // namespace gesture::pipeline
