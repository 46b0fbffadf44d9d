// The stream the espeak-ng helper program (espeak_child_main.cc) writes to its standard output and
// EspeakSynthesizer reads back: magic, version, status; on success the sample rate, word events, phoneme events,
// the phoneme string and the samples; on failure a message. Integers are native-endian: the helper runs on the
// same machine, from the same build. Internal to the speech module.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gesture::speech::espeak_stream {

inline constexpr uint32_t kMagic = 0x4B505347;  // "GSPK"
inline constexpr uint32_t kVersion = 2;         // 2: phoneme events and the phoneme string
inline constexpr size_t kPhonemeNameBytes = 8;  // espeak_EVENT::id.string, not NUL-terminated when full

enum class Status : int32_t { kOk = 0, kInitFailed = 1, kUnknownVoice = 2, kSynthFailed = 3, kBadArguments = 4 };

// The helper's arguments after its name, in this order (all integers, SpeechParams' fields).
inline constexpr int kArgumentCount = 6;  // voice rate_wpm pitch pitch_range volume word_gap_ms

}  // namespace gesture::speech::espeak_stream
