#include "sim/pose_sequence.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/json_util.h"

namespace gesture::sim {

PoseSequence PoseSequence::Parse(const std::string& json_text, const std::string& source, const SimModel& model) {
  const nlohmann::json doc = ParseJsonText(json_text, source, "pose.parse");
  if (!doc.is_object() || !doc.contains("keyframes") || !doc["keyframes"].is_array() || doc["keyframes"].empty()) {
    throw Error("pose.field", "expected an object with a non-empty array 'keyframes'",
                {.file = source, .field = "keyframes"});
  }
  PoseSequence seq;
  std::vector<double> current(model.joints().size(), 0.0);
  double last_time = -1.0;
  for (size_t k = 0; k < doc["keyframes"].size(); ++k) {
    const auto& key = doc["keyframes"][k];
    const std::string field = "keyframes[" + std::to_string(k) + "]";
    if (!key.is_object() || !key.contains("time_s") || !key["time_s"].is_number()) {
      throw Error("pose.field", "expected a number 'time_s'", {.file = source, .field = field + ".time_s"});
    }
    const double t = key["time_s"].get<double>();
    if (!std::isfinite(t) || t < 0.0 || t <= last_time) {
      throw Error("pose.order", "keyframe times must be finite, >= 0 and increasing; got " + FormatNumber(t),
                  {.file = source, .field = field + ".time_s"});
    }
    if (t > kMaxPoseDurationS) {
      throw Error("pose.duration",
                  "keyframe time " + FormatNumber(t) + " s is past the longest sequence, " +
                      FormatNumber(kMaxPoseDurationS) + " s",
                  {.file = source, .field = field + ".time_s"});
    }
    last_time = t;
    if (key.contains("targets")) {
      if (!key["targets"].is_object()) {
        throw Error("pose.field", "'targets' must map joint names to numbers",
                    {.file = source, .field = field + ".targets"});
      }
      for (const auto& [name, value] : key["targets"].items()) {
        const std::string vfield = field + ".targets." + name;
        if (!value.is_number()) throw Error("pose.field", "expected a number", {.file = source, .field = vfield});
        int index = -1;
        try {
          index = model.JointIndex(name);
        } catch (const Error& e) {
          throw Error("pose.unknown_joint", e.message(), {.file = source, .field = vfield});
        }
        const Joint& joint = model.joints()[static_cast<size_t>(index)];
        const double v = value.get<double>();
        if (v < joint.lower || v > joint.upper) {
          throw Error("pose.range",
                      "value " + FormatNumber(v) + " outside the joint range [" + FormatNumber(joint.lower) + ", " +
                          FormatNumber(joint.upper) + "]",
                      {.file = source, .field = vfield});
        }
        current[static_cast<size_t>(index)] = v;
      }
    }
    seq.keyframes_.push_back({t, current});
  }
  seq.duration_s_ = last_time;
  if (doc.contains("duration_s")) {
    const nlohmann::json& d = doc["duration_s"];
    if (!d.is_number()) {
      throw Error("pose.field", std::string("expected a number, got ") + d.type_name(),
                  {.file = source, .field = "duration_s"});
    }
    seq.duration_s_ = d.get<double>();
    if (!std::isfinite(seq.duration_s_) || seq.duration_s_ > kMaxPoseDurationS) {
      throw Error("pose.duration",
                  "duration_s " + FormatNumber(seq.duration_s_) + " s is past the longest sequence, " +
                      FormatNumber(kMaxPoseDurationS) + " s (10 minutes)",
                  {.file = source, .field = "duration_s"});
    }
  }
  if (!(seq.duration_s_ >= last_time)) {
    throw Error("pose.field", "duration_s must be at least the last keyframe time",
                {.file = source, .field = "duration_s"});
  }
  return seq;
}

PoseSequence PoseSequence::Load(const std::string& path, const SimModel& model) {
  return Parse(ReadFile(path), path, model);
}

void PoseSequence::TargetsAt(double t, std::vector<double>& targets) const {
  const auto after = std::upper_bound(keyframes_.begin(), keyframes_.end(), t,
                                      [](double time, const PoseKeyframe& k) { return time < k.time_s; });
  if (after == keyframes_.begin()) {
    targets = keyframes_.front().targets;
    return;
  }
  if (after == keyframes_.end()) {
    targets = keyframes_.back().targets;
    return;
  }
  const PoseKeyframe& a = *(after - 1);
  const PoseKeyframe& b = *after;
  const double w = (t - a.time_s) / (b.time_s - a.time_s);
  targets.resize(a.targets.size());
  for (size_t i = 0; i < a.targets.size(); ++i) targets[i] = a.targets[i] + w * (b.targets[i] - a.targets[i]);
}

}  // namespace gesture::sim
