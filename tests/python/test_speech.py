"""gesture.speak, Speech and Word: espeak-ng audio and word timings, imported timings, save()."""

import os

import numpy as np
import pytest

import gesture
from conftest import ROOT, SHORT_TEXT, run_cli

TEXTGRID = os.path.join(ROOT, "renders", "regression", "dog_field.TextGrid")


def test_audio_is_int16_mono_with_one_timing_per_word():
    s = gesture.speak(SHORT_TEXT)
    assert isinstance(s, gesture.Speech)
    assert s.text == SHORT_TEXT
    assert s.sample_rate == 22050
    assert s.audio.dtype == np.int16 and s.audio.ndim == 1
    assert s.duration_ms == pytest.approx(1000.0 * len(s.audio) / s.sample_rate)
    assert not s.audio.flags.writeable
    assert [w.text for w in s.words] == ["The", "huge", "wave", "crashed", "on", "the", "tiny", "boat"]
    starts = [w.start_ms for w in s.words]
    assert starts == sorted(starts)
    assert all(w.start_ms < w.end_ms <= s.duration_ms for w in s.words)
    assert s.words[1].to_dict() == {"text": "huge", "start_ms": s.words[1].start_ms, "end_ms": s.words[1].end_ms,
                                    "char_begin": 4, "char_end": 8}
    assert s.source.startswith("espeak-ng")


def test_save_writes_what_gesture_speak_writes(cli, tmp_path):
    run_cli(cli, "speak", "--text", SHORT_TEXT, "--rate", "180", "-o", str(tmp_path / "cli"))
    gesture.speak(SHORT_TEXT, rate_wpm=180).save(tmp_path / "py")
    for name in ("speech.wav", "words.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_the_same_text_gives_the_same_samples():
    a, b = gesture.speak("Same words, same sound."), gesture.speak("Same words, same sound.")
    assert np.array_equal(a.audio, b.audio)
    assert not np.array_equal(a.audio, gesture.speak("Same words, same sound.", pitch=70).audio)


def test_imported_timings_without_audio(cli, tmp_path):
    s = gesture.speak(timings=TEXTGRID)
    assert len(s.words) > 10 and s.words[0].text == "The"
    assert s.words[0].start_ms == pytest.approx(350.0)
    assert s.audio.shape == (0,) and s.sample_rate == 0
    s.save(tmp_path / "py")
    assert sorted(os.listdir(tmp_path / "py")) == ["words.json"]
    run_cli(cli, "speak", "--timings", TEXTGRID, "-o", str(tmp_path / "cli"))
    assert (tmp_path / "py" / "words.json").read_bytes() == (tmp_path / "cli" / "words.json").read_bytes()


def test_imported_timings_with_their_recording(tmp_path):
    spoken = gesture.speak(SHORT_TEXT)
    spoken.save(tmp_path)
    back = gesture.speak(SHORT_TEXT, timings=tmp_path / "words.json", audio=tmp_path / "speech.wav")
    assert np.array_equal(back.audio, spoken.audio)
    assert back.sample_rate == spoken.sample_rate
    # words.json keeps the times to the microsecond
    assert [w.start_ms for w in back.words] == pytest.approx([w.start_ms for w in spoken.words], abs=1e-3)


def test_errors():
    with pytest.raises(gesture.Error) as caught:
        gesture.speak(SHORT_TEXT, rate_wpm=1000)
    assert (caught.value.id, caught.value.field) == ("speech.params", "rate_wpm")
    with pytest.raises(gesture.Error) as caught:
        gesture.speak(SHORT_TEXT, voice="no-such-voice")
    assert caught.value.id == "speech.voice"
    with pytest.raises(gesture.Error) as caught:
        gesture.speak("")
    assert (caught.value.id, caught.value.field) == ("python.params", "text")
    with pytest.raises(gesture.Error) as caught:
        gesture.speak(SHORT_TEXT, audio="take.wav")
    assert (caught.value.id, caught.value.field) == ("python.params", "audio")
    with pytest.raises(gesture.Error) as caught:
        gesture.speak("A different sentence entirely.", timings=TEXTGRID)
    assert caught.value.id == "timings.mismatch"
