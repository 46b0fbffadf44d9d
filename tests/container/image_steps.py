"""Helpers of build_rootfs.sh: read the Containerfile and render-job.yaml, copy the build context, check a shard.

  image_steps.py steps CONTAINERFILE        its instructions, one per line (continuations joined, no comments)
  image_steps.py copy ROOT DEST             copy ROOT into DEST, leaving out what ROOT/.containerignore names
  image_steps.py argv JSON_ARRAY...         the strings of the JSON arrays, one per line (ENTRYPOINT + CMD)
  image_steps.py job YAML                   the pod's command + args, one per line (checks GESTURE_SHARD_COUNT)
  image_steps.py check OUT UID              the shard's batch.json and files (shard 1 of 2 of the test manifest)
"""
import fnmatch
import json
import os
import re
import shutil
import sys


def steps(containerfile):
    text = re.sub(r"\\\n", " ", open(containerfile).read())
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            print(line)


def copy(root, dest):
    # .containerignore as podman and docker read it: patterns matched against a path and each of its parent
    # folders, the last matching pattern decides, "!" includes again.
    patterns = []
    for line in open(os.path.join(root, ".containerignore")):
        line = line.strip()
        if line and not line.startswith("#"):
            patterns.append((line.startswith("!"), line.lstrip("!").strip("/")))

    def excluded(rel):
        parts = rel.split("/")
        prefixes = ["/".join(parts[:i]) for i in range(1, len(parts) + 1)]
        result = False
        for negated, pattern in patterns:
            if any(fnmatch.fnmatchcase(p, pattern) for p in prefixes):
                result = not negated
        return result

    count = 0
    for folder, dirs, files in os.walk(root):
        rel_folder = os.path.relpath(folder, root)
        # a folder is walked unless it is excluded and no "!" pattern reaches inside it
        dirs[:] = [d for d in dirs
                   if not excluded(os.path.normpath(os.path.join(rel_folder, d)))
                   or any(n and p.startswith(os.path.normpath(os.path.join(rel_folder, d)) + "/") for n, p in patterns)]
        for f in files:
            rel = os.path.normpath(os.path.join(rel_folder, f))
            if excluded(rel):
                continue
            target = os.path.join(dest, rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.copy2(os.path.join(root, rel), target, follow_symlinks=False)
            count += 1
    print(f"[container test] copied {count} files")


def argv(arrays):
    for array in arrays:
        for arg in json.loads(array):
            print(arg)


def job(yaml_path):
    import yaml
    spec = yaml.safe_load(open(yaml_path))["spec"]
    container = spec["template"]["spec"]["containers"][0]
    env = {e["name"]: e["value"] for e in container.get("env", [])}
    if str(env.get("GESTURE_SHARD_COUNT")) != str(spec["completions"]):
        sys.exit(f"{yaml_path}: GESTURE_SHARD_COUNT {env.get('GESTURE_SHARD_COUNT')} differs from completions "
                 f"{spec['completions']}")
    for arg in container["command"] + container["args"]:
        print(arg)


def check(out, uid):
    report = json.load(open(os.path.join(out, "batch.json")))
    assert report["shard"] == {"index": 1, "count": 2}, report["shard"]
    assert [i["id"] for i in report["items"]] == ["calm", "sun"], report["items"]
    for item in report["items"]:
        assert item["status"] == "passed", item
    assert report["totals"]["all_passed"], report["totals"]
    for name in ["speech.wav", "timing.json", "timeline.json", "batch_item.json", "video.mp4", "contact_sheet.png"]:
        path = os.path.join(out, "calm", name)
        assert os.path.getsize(path) > 0, path
        assert os.stat(path).st_uid == uid, (path, "not written by the image's user")
    assert os.path.getsize(os.path.join(out, "sun", "timing.json")) > 0
    assert not os.path.exists(os.path.join(out, "sun", "video.mp4")), "video: false wrote a video"
    # the default mapping resolved inside the installed data root, not the removed source folder
    settings = json.load(open(os.path.join(out, "calm", "batch_item.json")))
    text = json.dumps(settings)
    assert "/usr/src/gesture" not in text, settings
    print("[container test] shard 1/2 passed:", json.dumps(report["totals"], sort_keys=True))


if __name__ == "__main__":
    command, args = sys.argv[1], sys.argv[2:]
    if command == "steps":
        steps(*args)
    elif command == "copy":
        copy(*args)
    elif command == "argv":
        argv(args)
    elif command == "job":
        job(*args)
    elif command == "check":
        check(args[0], int(args[1]))
    else:
        sys.exit(f"unknown command {command}")
