// Animation library index (animation/library.h): the index text is fuzzed, resolved against the shipped
// animations/ folder so that the clip files it names are the real ones, and linted as `gesture lint` does.
// Clip paths may name anything, devices too: ReadFile refuses what is not a regular file (/dev/zero as a clip
// used to be read without end), so only /proc and /sys stay skipped (regular files that describe the machine).
#include "animation/library.h"
#include "animation/robot_limits.h"
#include "core/paths.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::animation::RobotLimits robot =
      gesture::animation::LoadRobotLimits(gesture::DataPath("robots/haru/haru.urdf"));
  static const std::string index_path = gesture::DataPath("animations/library.json");
  const std::string text = gesture::fuzz::Bytes(data, size);
  for (const char* special : {"/proc", "/sys"})
    if (text.find(special) != std::string::npos) return -1;  // -1: not added to the corpus
  gesture::fuzz::RejectsCleanly([&] {
    (void)gesture::animation::IsLibraryIndex(text);
    (void)gesture::animation::LintLibraryText(text, index_path, robot);
  });
  return 0;
}
