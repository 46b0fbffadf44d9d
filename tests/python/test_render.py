"""gesture.render and Render: the same files as `gesture render`, the results as Python objects, the temporary
folder, errors, threads and Ctrl-C."""

import concurrent.futures
import gc
import json
import os
import subprocess
import sys
import tempfile
import textwrap

import numpy as np
import pytest

import gesture
from conftest import DEMO_TEXT, SHORT_TEXT, needs_render, run_cli

pytestmark = needs_render

# Written by the render job in the same bytes every run (review.html and timeline.png are checked by their own
# suites; speech.wav by test_speech).
DETERMINISTIC = ["words.json", "prediction.json", "timeline.json", "timeline.bml", "captions.vtt", "timing.json",
                 "trajectory.csv", "trajectory.bvh", "trajectory.json"]


def test_timing_json_is_byte_identical_to_the_clis(cli, demo_render, tmp_path):
    run_cli(cli, "render", "--text", DEMO_TEXT, "--emotion", "joy", "-o", str(tmp_path), "--model", "baseline",
            "--no-video", "--quality", "draft")
    for name in DETERMINISTIC:
        assert open(demo_render.files[name], "rb").read() == (tmp_path / name).read_bytes(), name
    assert set(demo_render.files) == set(os.listdir(tmp_path))


def test_results_are_the_files_as_objects(demo_render):
    r = demo_render
    assert not r.owns_folder and os.path.isdir(r.folder)
    assert r.emotion == "joy" and r.text == DEMO_TEXT
    with open(r.files["timing.json"]) as f:
        assert r.timing == json.load(f)
    with open(r.files["timeline.json"]) as f:
        assert r.timeline == json.load(f)
    assert r.passed == r.timing["summary"]["pass"]
    assert r.timing["summary"]["gestures"] == len(r.timing["gestures"]) > 0
    assert all(g["frame_reason"] == "no_video" for g in r.timing["gestures"])
    assert r.frames == 0 and "video.mp4" not in r.files
    assert [w.text for w in r.words][:3] == ["When", "I", "was"]
    assert len(r.predictions) == len(r.words)
    assert [p.word for p in r.predictions] == [w.text for w in r.words]


def test_trajectory_shapes(demo_render):
    r = demo_render
    frames, joints = r.trajectory.shape
    assert r.trajectory.dtype == np.float64 and r.velocity.shape == (frames, joints)
    assert joints == len(r.joint_names) > 0 and "neck_pitch" in r.joint_names
    assert r.times.shape == (frames,) and r.fps == 30.0
    assert np.allclose(np.diff(r.times), 1.0 / 30.0, atol=2e-3)
    audio_s = r.timeline["audio_end_ms"] / 1000.0
    assert abs(frames / r.fps - audio_s) < 1.0
    neck = r.joint("neck_pitch")
    assert np.array_equal(neck, r.trajectory[:, r.joint_names.index("neck_pitch")])
    assert np.ptp(neck) > 0.01, "the head moves"
    # the same motion as trajectory.json (ROS JointTrajectory, the video rate)
    with open(r.files["trajectory.json"]) as f:
        ros = json.load(f)
    assert ros["joint_names"] == r.joint_names
    assert len(ros["points"]) == frames
    assert np.allclose(ros["points"][10]["positions"], r.trajectory[10], atol=1e-6)
    with pytest.raises(gesture.Error) as caught:
        r.joint("elbow")
    assert (caught.value.id, caught.value.field) == ("python.params", "name")


def test_without_output_the_render_owns_a_temporary_folder():
    r = gesture.render(SHORT_TEXT, "surprise", model="baseline", video=False)
    folder = r.folder
    assert r.owns_folder and os.path.isfile(os.path.join(folder, "timing.json"))
    assert repr(r).startswith("<gesture.Render surprise: ") and "(temporary)" in repr(r)
    r.close()
    assert not os.path.exists(folder) and not r.owns_folder
    assert r.timing["summary"]["gestures"] >= 1, "the results stay"

    with gesture.render(SHORT_TEXT, "joy", model="baseline", video=False) as r:
        folder = r.folder
        assert os.path.isdir(folder)
    assert not os.path.exists(folder)

    r = gesture.render(SHORT_TEXT, "joy", model="baseline", video=False)
    folder = r.folder
    del r
    gc.collect()
    assert not os.path.exists(folder)


def test_one_video_render(tmp_path):
    r = gesture.render(SHORT_TEXT, "surprise", output=tmp_path, model="baseline", quality="draft", size=(160, 120))
    assert r.frames > 0
    assert {"video.mp4", "contact_sheet.png", "review.html"} <= set(r.files)
    assert all(os.path.isfile(p) for p in r.files.values())
    assert "video" in r.timing and isinstance(r.timing["video"]["pass"], bool)
    assert abs(r.trajectory.shape[0] - r.frames) <= 1
    r.close()
    assert os.path.isdir(tmp_path) and os.path.isfile(tmp_path / "video.mp4"), "an output folder is the caller's"


def test_errors_carry_the_clis_ids(tmp_path):
    (tmp_path / "keep.txt").write_text("before")
    cases = [
        (dict(text=""), "render.params", "text"),
        (dict(text=SHORT_TEXT, emotion="bored"), "emotion.unknown", ""),
        (dict(text=SHORT_TEXT, size=(15, 10)), "python.params", "size"),
        (dict(text=SHORT_TEXT, lead_ms=-500), "python.params", "lead_ms"),
        (dict(text=SHORT_TEXT, quality="ultra"), "render.quality", ""),
        (dict(text=SHORT_TEXT, fps=0.5), "render.params", "fps"),
        (dict(text=SHORT_TEXT, rate_wpm=10), "speech.params", "rate_wpm"),
        (dict(text=SHORT_TEXT, mapping=tmp_path / "missing.json"), "io.read", ""),
    ]
    temporary = set(os.listdir(tempfile.gettempdir()))
    for kwargs, error_id, field in cases:
        with pytest.raises(gesture.Error) as caught:
            gesture.render(video=False, model="baseline", output=tmp_path, **kwargs)
        assert caught.value.id == error_id, (kwargs, str(caught.value))
        if field:
            assert caught.value.field == field, (kwargs, str(caught.value))
        with pytest.raises(gesture.Error):
            gesture.render(video=False, model="baseline", **kwargs)
    assert os.listdir(tmp_path) == ["keep.txt"], "a failed render leaves the folder as it was"
    left = {n for n in set(os.listdir(tempfile.gettempdir())) - temporary if n.startswith("gesture-render-")}
    assert not left, "a failed render removes its temporary folder"


def test_renders_in_threads_give_the_sequential_results():
    emotions = ["joy", "sadness"]
    sequential = [gesture.render(SHORT_TEXT, e, model="baseline", video=False).timing for e in emotions]
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(lambda e: gesture.render(SHORT_TEXT, e, model="baseline", video=False).timing,
                                 emotions))
    assert threaded == sequential


# A render interrupted by SIGINT (what Ctrl-C in a terminal or a notebook's "interrupt kernel" sends) raises
# KeyboardInterrupt, leaves its output folder as it was and its temporary folder removed, and kills its ffmpeg.
CTRL_C_SCRIPT = textwrap.dedent("""
    import os, signal, sys, threading, time
    import gesture
    text = " ".join([sys.argv[2]] * 3)
    def interrupted(**kwargs):
        timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        try:
            gesture.render(text, "joy", model="baseline", quality="draft", size=(160, 120), **kwargs)
            return "finished"
        except KeyboardInterrupt:
            return "interrupted"
        finally:
            timer.cancel()
    print(interrupted(output=sys.argv[1]))
    print(interrupted())
    try:
        os.waitpid(-1, os.WNOHANG)
        print("a child is left")
    except ChildProcessError:
        print("no child left")
    print(gesture.render("Still works.", "joy", model="baseline", video=False).timing["summary"]["gestures"] >= 0)
""")


def test_ctrl_c_stops_the_render_and_cleans_up(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("before")
    temp = tmp_path / "tmp"
    temp.mkdir()
    env = dict(os.environ, TMPDIR=str(temp))
    done = subprocess.run([sys.executable, "-c", CTRL_C_SCRIPT, str(out), DEMO_TEXT], capture_output=True,
                          text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split("\n")[:4] == ["interrupted", "interrupted", "no child left", "True"], done.stdout
    assert os.listdir(out) == ["keep.txt"]
    assert os.listdir(temp) == []
