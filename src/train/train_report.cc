// TrainReport's JSON (train_report.json, sweep.json) needs no torch: it lives in gesture_train_data, so every
// build can write and read it.
#include <nlohmann/json.hpp>

#include "train/trainer.h"

namespace gesture::train {

nlohmann::json TrainReport::ToJson() const {
  nlohmann::json h = nlohmann::json::array();
  for (const auto& e : history)
    h.push_back({{"epoch", e.epoch},
                 {"train_loss", e.train_loss},
                 {"validation_loss", e.validation_loss},
                 {"validation_f1", e.validation_f1},
                 {"learning_rate", e.learning_rate},
                 {"seconds", e.seconds},
                 {"words_per_second", e.words_per_second}});
  return {{"positive_classes", positive_classes},
          {"validation_split", validation_split},
          {"best_epoch", best_epoch},
          {"best_validation_loss", best_validation_loss},
          {"pos_weight", pos_weight},
          {"train_words", train_words},
          {"validation_words", validation_words},
          {"steps", steps},
          {"words_per_second", words_per_second},
          {"device", device},
          {"threads", threads},
          {"placement_threshold", placement_threshold},
          {"validation_f1_at_0.5", validation_f1_at_half},
          {"validation_f1_at_threshold", validation_f1_at_threshold},
          {"validation_predicted_rate", validation_predicted_rate},
          {"validation_label_rate", validation_label_rate},
          {"history", h}};
}

}  // namespace gesture::train
