"""The gesture testbed from Python: predict gestures per word, speak, render on the simulated robot, and check
stroke timing.

The same modules as the `gesture` command line, without a subprocess: results come back as Python objects (the
timing report as the dict of timing.json, trajectories as numpy arrays), errors as gesture.Error with the CLI's
ids. Long calls release the GIL and stop cleanly on Ctrl-C. docs/python.md has the whole API and an example.

This stub is checked against the module by tests/python/test_stub.py (names and parameters).
"""

import os
from typing import Any, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

PathLike = Union[str, os.PathLike]

__version__: str
"""The version, as `gesture --version` prints it."""

EMOTIONS: tuple[str, ...]
"""The eight emotions, canonical names: neutral, joy, sadness, anger, fear, surprise, disgust, contempt."""

def data_root() -> str:
    """The folder robots/, animations/ and models/ are read from: $GESTURE_ROOT if set, else the checkout the
    module was built from."""

class Error(Exception):
    """An error of the testbed, with the stable id of docs/errors.md and where it was found.

    str(error) reads as the command line prints it: "[gesture.<id>] <file>:<line>: <field>: <message>".
    """

    id: str
    """The stable identifier, e.g. "emotion.unknown"."""
    message: str
    """The message without id and location."""
    file: str
    """The file the problem is in ("" when none)."""
    line: int
    """Its 1-based line (0 when unknown)."""
    column: int
    """Its 1-based column (0 when unknown)."""
    field: str
    """The field or argument it is about ("" when none)."""
    def __init__(
        self, what: str, *, id: str = "", message: str = "", file: str = "", line: int = 0, column: int = 0,
        field: str = ""
    ) -> None: ...

# --- predict -------------------------------------------------------------------------------------------------

class WordPrediction:
    """The predictor's answer for one word: whether an iconic gesture goes there and how intensely."""

    @property
    def word(self) -> str:
        """The word as written in the text."""
    @property
    def index(self) -> int:
        """Its position among the text's words, from 0."""
    @property
    def placement(self) -> bool:
        """True when a gesture is placed on the word (a gesture mark overrides the model)."""
    @property
    def probability(self) -> float:
        """P(iconic gesture on this word), 0..1."""
    @property
    def intensity(self) -> float:
        """The predicted gesture intensity, 0..1."""
    def to_dict(self) -> dict[str, Any]:
        """The fields as a dict (a row for pandas.DataFrame)."""

@overload
def predict(
    text: str, emotion: str = "neutral", model: Optional[PathLike] = None, mapping: Optional[PathLike] = None
) -> list[WordPrediction]:
    """Predicts, for every word of `text`, whether the robot makes an iconic gesture there and how intensely.

    `emotion` is one of EMOTIONS ("happiness" is joy). `model`: None for the default predictor (what
    models/default.json names), "baseline" for the lexical baseline, or a model directory. Gesture marks in the
    text (docs/markup.md) are removed and applied, `mapping` giving the bins of clip= and bin= marks. Loaded
    models are kept for the next call. Raises Error: emotion.unknown, predict.text (no words), markup.*, the
    model's errors.
    """

@overload
def predict(
    texts: Sequence[str], emotion: str = "neutral", model: Optional[PathLike] = None,
    mapping: Optional[PathLike] = None
) -> list[list[WordPrediction]]:
    """The batch form: one list of predictions per text, in order, with one model load. Errors name the text
    as the field "texts[i]"."""

def model_name(model: Optional[PathLike] = None) -> str:
    """The predictor `model` selects, as prediction.json names it: "lexical-baseline" or "perceiver DIR"."""

# --- speak ---------------------------------------------------------------------------------------------------

class Word:
    """One word of an utterance and when it is said."""

    @property
    def text(self) -> str:
        """The word as written in the text."""
    @property
    def start_ms(self) -> float:
        """Its onset in the audio, in ms."""
    @property
    def end_ms(self) -> float:
        """Its end in the audio, in ms."""
    @property
    def char_begin(self) -> int:
        """Byte offset of the word in the UTF-8 text."""
    @property
    def char_end(self) -> int:
        """Byte offset just past the word."""
    def to_dict(self) -> dict[str, Any]:
        """The fields as a dict (a row for pandas.DataFrame)."""

class Speech:
    """Speech with word timings: what `gesture speak` writes."""

    @property
    def text(self) -> str:
        """The text that was spoken (gesture marks removed)."""
    @property
    def words(self) -> list[Word]:
        """One Word per word of the text, in order."""
    @property
    def audio(self) -> npt.NDArray[np.int16]:
        """The audio as a read-only 1-D int16 array (mono PCM16); empty for timings without a recording."""
    @property
    def sample_rate(self) -> int:
        """Samples per second (espeak-ng: 22050); 0 without audio."""
    @property
    def duration_ms(self) -> float:
        """The audio's (or the imported timings') length in ms."""
    @property
    def source(self) -> str:
        """What made it, as words.json says."""
    def save(self, folder: PathLike) -> None:
        """Writes FOLDER/speech.wav (when there is audio) and FOLDER/words.json, as `gesture speak -o FOLDER`."""

def speak(
    text: str = "", voice: str = "en-us", rate_wpm: int = 160, pitch: int = 50, pitch_range: int = 50,
    volume: int = 100, word_gap_ms: int = 0, timings: Optional[PathLike] = None, audio: Optional[PathLike] = None
) -> Speech:
    """Synthesizes `text` with espeak-ng: the audio and when each word is said (byte-identical in every run).

    With `timings` (a Praat TextGrid or JSON timings file) nothing is synthesized: the file's words are matched to
    `text` (optional) and `audio` (a mono WAV, optional) is read. Raises Error: speech.params (field rate_wpm,
    ...), speech.voice, speech.text, timings.*, wav.*, python.params.
    """

# --- render --------------------------------------------------------------------------------------------------

class Render:
    """One render: its folder of files (what `gesture render -o FOLDER` writes) and its results. Without an output
    folder it lives in a temporary folder that close(), a `with` block's end or the object's deletion removes."""

    @property
    def folder(self) -> str:
        """The folder its files are in (absolute)."""
    @property
    def owns_folder(self) -> bool:
        """True while it holds a temporary folder of its own."""
    @property
    def emotion(self) -> str:
        """The emotion it was rendered in (canonical name)."""
    @property
    def text(self) -> str:
        """What was spoken (gesture marks removed)."""
    @property
    def timing(self) -> dict[str, Any]:
        """The timing report: the dict json.load gives for its timing.json (docs/timing-checks.md)."""
    @property
    def timeline(self) -> dict[str, Any]:
        """The scheduled timeline: the dict of its timeline.json (docs/timeline-format.md)."""
    @property
    def trajectory(self) -> npt.NDArray[np.float64]:
        """Joint positions at the video rate, frames x joints, columns in joint_names order."""
    @property
    def velocity(self) -> npt.NDArray[np.float64]:
        """Joint velocities, the same shape as trajectory."""
    @property
    def times(self) -> npt.NDArray[np.float64]:
        """The time of each trajectory row, in seconds from the start."""
    @property
    def joint_names(self) -> list[str]:
        """The trajectory's columns."""
    @property
    def fps(self) -> float:
        """The trajectory's (and video's) frame rate."""
    @property
    def frames(self) -> int:
        """Video frames rendered (0 with video=False)."""
    @property
    def words(self) -> list[Word]:
        """The spoken words and their timings."""
    @property
    def predictions(self) -> list[WordPrediction]:
        """The per-word predictions it scheduled, marks applied."""
    @property
    def files(self) -> dict[str, str]:
        """The files it wrote, in writing order: {name: path}."""
    @property
    def passed(self) -> bool:
        """timing["summary"]["pass"]: every stroke in the lenient band and, with video, the video's check."""
    def joint(self, name: str) -> npt.NDArray[np.float64]:
        """One joint's column of the trajectory."""
    def close(self) -> None:
        """Removes its temporary folder, if it owns one; the results stay."""
    def __enter__(self) -> "Render": ...
    def __exit__(self, *args: Any) -> None: ...

def render(
    text: str = "", emotion: str = "neutral", output: Optional[PathLike] = None, quality: str = "draft",
    video: bool = True, mapping: Optional[PathLike] = None, model: Optional[PathLike] = None,
    timings: Optional[PathLike] = None, audio: Optional[PathLike] = None, size: tuple[int, int] = (640, 480),
    camera: str = "three_quarter", fps: float = 30.0, voice: str = "en-us", rate_wpm: int = 160,
    lead_ms: float = -80.0, lag_compensation: bool = True, coarticulate: bool = True, beats: bool = True,
    robot: Optional[PathLike] = None, urdf: Optional[PathLike] = None, progress: bool = False
) -> Render:
    """The main job, as `gesture render`: speak `text` (or use `timings` + `audio`), predict gestures per word for
    `emotion`, schedule clips from `mapping`, play them on the simulated robot, render the video and measure
    every stroke.

    output: the folder to write; None renders into a temporary folder the Render owns. quality: "draft" (the
    default here; the CLI's is review), "review" or "final". video=False simulates and measures only (--no-video).
    model: None (models/default.json's), "baseline" or a model directory. size: (width, height), even, >= 16.
    The other arguments are the CLI's flags of the same names. Releases the GIL; Ctrl-C stops it and leaves
    `output` as it was. Raises Error with the CLI's ids (render.params, speech.*, timings.*, markup.*, ...).
    Only where the module was built with MuJoCo/OSMesa (GESTURE_WITH_GL).
    """

# --- check ---------------------------------------------------------------------------------------------------

class Finding:
    """One reason a check failed, as `gesture check` prints it."""

    @property
    def kind(self) -> str:
        """"outside_band", "disagreement", "video", or against a golden "moved", "appeared", "vanished",
        "clip_changed", "beat_appeared", "beat_vanished", "beat_amplitude"."""
    @property
    def gesture(self) -> int:
        """Index into timing["gestures"] for outside_band and disagreement; -1 otherwise."""
    @property
    def word(self) -> str:
        """The word ("" for video findings and beats)."""
    @property
    def word_index(self) -> int:
        """The word's index (-1 for video findings)."""
    @property
    def clip(self) -> str:
        """The clip (a beat's joint; "" for video findings)."""
    @property
    def message(self) -> str:
        """The line `gesture check` prints after "FAIL "."""

class CheckResult:
    """A timing report judged as `gesture check` judges it."""

    @property
    def passed(self) -> bool:
        """True when the check passed (what exits 0 at the command line)."""
    @property
    def findings(self) -> list[Finding]:
        """Every reason it failed; empty when it passed."""
    @property
    def timing_path(self) -> str:
        """The timing.json that was read."""
    @property
    def timing(self) -> dict[str, Any]:
        """The report that was checked, as the dict of its timing.json."""
    @property
    def outside_band(self) -> list[int]:
        """Indices into timing["gestures"] of the gestures outside the band."""
    @property
    def text(self) -> str:
        """The report exactly as `gesture check` prints it."""
    def __bool__(self) -> bool: ...

def check(
    target: Union[PathLike, Render], golden: Optional[Union[PathLike, Render]] = None, band: str = "tight",
    tolerance_ms: Optional[float] = None, max_disagreement_ms: Optional[float] = None
) -> CheckResult:
    """Judges a render's timing as `gesture check` does: every gesture against the band ("tight", the default
    here: -160..0 ms; "lenient", the CLI's default: |delta| <= 500 ms), frame against simulated stroke, the
    delivered video's check, and with `golden` every time against the golden's. `target` and `golden`: a render
    folder, a timing.json or a Render. Raises Error: report.read, report.input, golden.params, python.params."""

def load_timing(path: PathLike) -> dict[str, Any]:
    """A timing.json (or a render folder's), validated as `gesture check` reads it, as the same dict as
    Render.timing. Raises Error report.read or report.input naming the file and field."""

# --- library -------------------------------------------------------------------------------------------------

class Clip:
    """One animation clip of a library (docs/animation-format.md)."""

    @property
    def name(self) -> str:
        """Its name, as the library index lists it."""
    @property
    def source(self) -> str:
        """The file it was loaded from."""
    @property
    def duration_s(self) -> float:
        """Its length in seconds."""
    @property
    def loop(self) -> bool:
        """True for the looping idle clip."""
    @property
    def stroke_joint(self) -> str:
        """The joint whose extremum is the stroke."""
    @property
    def emotion(self) -> str:
        """The emotion it was made for ("" for idle)."""
    @property
    def intensity_bin(self) -> str:
        """The intensity bin it was made for ("" for idle)."""
    @property
    def sync(self) -> dict[str, float]:
        """Its BML sync points in seconds from its start: start, ready, stroke, relax, end."""
    @property
    def joints(self) -> list[str]:
        """The joints it moves, in the order of sample()'s columns."""
    def sample(self, times: Sequence[float]) -> npt.NDArray[np.float64]:
        """The joint values at each of `times` (seconds from the clip's start): len(times) x len(joints)."""

class LintReport:
    """Every problem of a library index and its clips (gesture lint)."""

    @property
    def index(self) -> str:
        """The library index that was checked."""
    @property
    def ok(self) -> bool:
        """True when there is no issue."""
    @property
    def issues(self) -> list[Error]:
        """The problems, as Error objects (not raised), in index order."""
    @property
    def notes(self) -> list[Error]:
        """Remarks that are not problems (library.single_variant, library.no_beats)."""
    @property
    def clip_count(self) -> int:
        """Distinct clips that were read."""
    @property
    def entry_count(self) -> int:
        """(emotion, bin) entries."""
    @property
    def clip_files(self) -> list[str]:
        """Every clip file the index names, valid or not."""
    def __bool__(self) -> bool: ...

def lint_library(path: Optional[PathLike] = None, urdf: Optional[PathLike] = None) -> LintReport:
    """Checks a library index and every clip it names against the robot's URDF limits, collecting every problem
    (gesture lint --mapping PATH). None: animations/library.json, robots/haru/haru.urdf. Raises Error only for an
    unreadable URDF (robot.*)."""

class Library:
    """An animation library (mapping): intensity bins, clips per emotion x bin, the idle clip."""

    def __init__(self, path: Optional[PathLike] = None, urdf: Optional[PathLike] = None) -> None:
        """Loads and validates a library index and its clips against the robot's URDF (None: the shipped
        animations/library.json and robots/haru/haru.urdf). Raises Error at the first problem (library.*,
        clip.*); lint_library() lists them all."""
    @property
    def name(self) -> str:
        """The library's name."""
    @property
    def source(self) -> str:
        """Its index file."""
    @property
    def bins(self) -> list[tuple[str, float, float]]:
        """The intensity bins as (name, min, max)."""
    @property
    def clips(self) -> list[Clip]:
        """Every distinct clip, idle first, then in index order."""
    @property
    def idle(self) -> Clip:
        """The looping idle clip."""
    def clip(self, name: str) -> Clip:
        """The clip named `name`. Raises Error library.value when there is none."""
    def clips_for(self, emotion: str, bin: str) -> list[Clip]:
        """The clips of one emotion x bin, in variant order."""
    def bin_for(self, intensity: float) -> str:
        """The name of the bin an intensity (clamped to [0, 1]) falls in."""
    def choose(self, emotion: str, intensity: float, word_index: int = 0, previous_clip: str = "") -> Clip:
        """The clip the scheduler plays for a gesture of this emotion and intensity on word `word_index`, after
        a gesture that played `previous_clip`."""
    def entries(self) -> list[dict[str, Any]]:
        """One dict per (emotion, bin, clip): rows for pandas.DataFrame."""
    def lint(self) -> LintReport:
        """lint_library() of this library's index and URDF."""
