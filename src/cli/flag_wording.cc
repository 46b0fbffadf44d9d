#include "cli/flag_wording.h"

#include <array>

namespace gesture::cli {
namespace {

// Every module error that names a params field a flag sets (docs/errors.md, "Module parameters").
constexpr std::array kFieldFlags = {
    FieldFlag{"render.params", "text", "--text"},
    FieldFlag{"render.params", "audio_path", "--audio"},
    FieldFlag{"render.params", "output_dir", "--output"},
    FieldFlag{"render.params", "fps", "--fps"},
    FieldFlag{"grid.params", "output_dir", "--output"},
    FieldFlag{"grid.params", "word_index", "--word"},
    FieldFlag{"golden.params", "tolerance_ms", "--tolerance-ms"},
    FieldFlag{"golden.params", "max_disagreement_ms", "--max-disagreement-ms"},
    FieldFlag{"regress.case", "cases", "--case"},
    FieldFlag{"batch.params", "jobs", "--jobs"},
    FieldFlag{"batch.params", "output_dir", "--output"},
    FieldFlag{"batch.shard", "shard", "--shard"},
    FieldFlag{"bench.params", "text", "--text"},
    FieldFlag{"bench.section", "only", "--only"},
    FieldFlag{"beat2.positive_classes", "positive_classes", "--positive-classes"},
    FieldFlag{"train.device", "device", "--device"},
    FieldFlag{"lint.usage", "animations_dir", "--animations"},
    FieldFlag{"predictor.threads", "threads", "--threads"},
};

}  // namespace

std::string_view FlagOfField(std::string_view id, std::string_view field) {
  for (const FieldFlag& entry : kFieldFlags) {
    if (entry.id == id && entry.field == field) return entry.flag;
  }
  return {};
}

Error InFlagWording(const Error& error) {
  const std::string_view flag = FlagOfField(error.id(), error.where().field);
  if (flag.empty()) return error;
  Location where = error.where();
  where.field = std::string(flag);
  return Error(error.id(), error.message(), where);
}

std::string FlagWording(const Error& error) { return InFlagWording(error).what(); }

}  // namespace gesture::cli
