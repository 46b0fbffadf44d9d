// Module check: when strokes really happen (from the simulation and the frames), as a timing report; lag calibration.
// When does a gesture's stroke really happen? Two independent measurements of the played motion:
//  - from the simulation: the time of peak displacement of the clip's stroke joint from the rest pose, in the
//    direction of the clip's stroke (a nod down peaks at its lowest point, whatever the wind-up before it), the
//    same definition the clips use for their stroke sync point;
//  - from the rendered frames: the time of peak pixel displacement (mean absolute difference to the frame of the
//    rest pose), refined between frames with a parabola through the peak and its neighbours.
// The bands a measured stroke is judged by are report/bands.h.
#pragma once

#include <string_view>
#include <vector>

#include "image/image.h"
#include "sim/sim.h"

namespace gesture::check {

// Search window and reference for one gesture, in seconds of playback time.
struct StrokeWindow {
  double reference_s = 0.0;  // when the robot showed the rest pose the displacement is measured from
  double begin_s = 0.0;      // search the peak in [begin_s, end_s]
  double end_s = 0.0;
  int direction = 0;  // +1: the stroke is a maximum of the joint, -1: a minimum, 0: either (|displacement|)
};

// Peak of direction * (q(t) - q(reference)) (|q - q(reference)| for direction 0) of one joint column of the trajectory.
// Throws Error "check.window" when the window holds no samples.
double SimStrokeTime(const sim::Trajectory& trajectory, int joint_column, const StrokeWindow& window);

// Peak mean-abs pixel difference to the frame at the reference time; frames[i] was shown at frame_times_s[i].
double FrameStrokeTime(const std::vector<double>& frame_times_s, const std::vector<image::Image>& frames,
                       const StrokeWindow& window);
// The same from each frame's mean-abs pixel difference to the reference frame (rest_difference[i] for the frame
// shown at frame_times_s[i]), so frames can be compared as they are rendered and then dropped. Only the
// differences within 0.1 s of the window are used.
double FrameStrokeTime(const std::vector<double>& frame_times_s, const std::vector<double>& rest_difference,
                       const StrokeWindow& window);
// Index of the time nearest t in increasing times (the earlier one on a tie); times must not be empty.
size_t NearestIndex(const std::vector<double>& times, double t);

}  // namespace gesture::check
