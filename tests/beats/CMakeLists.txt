# Beat events of an utterance from audio onsets, stressed syllables and word timings (GL-free).
gesture_add_test(beats beat_events LIBS gesture_beats)
