// WAV (speech/wav.h): the bytes of `--audio FILE` decoded as ReadWav does, then encoded again by the writer of
// speech.wav, which must take whatever the reader accepts.
#include "fuzz_support.h"
#include "speech/wav.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto audio = gesture::speech::DecodeWav(bytes, "fuzz.wav");
    (void)audio.info.duration_ms();
    (void)gesture::speech::EncodeWav(audio.samples, audio.info.sample_rate, audio.info.channels);
  });
  return 0;
}
