#!/usr/bin/python3
"""Every file of the shared corpus, taken as a user hands it over.

The corpus (`../shared/corpus` beside the checkout, or $ODORI_CORPUS) holds files other people
made for other tools: Webots motions, motion captures, robot models, Choregraphe behaviors. Each
goes through the command a user would run, and the result is checked for what it means:

  .motion             `odori space learn`: learned, and every value past NAO's limits (found here,
                      independently, from the file and the URDF) reported as clamped
  .xar, .pml folders  `odori space learn`: every timeline learned as a routine
  .bvh                `odori observe` without music: keyposes at least once per 4 s of motion,
                      and the routine they make danced by `odori play` without a fall
  .urdf               `odori render pose` draws a robot; `odori robot info` gives a NAO the same
                      mass and sole frames as odori's own

Any other file (but the corpus's own notes, *.md) fails the test: a new kind of material needs a
check of its own. A corpus that is not there fails too, naming where it was looked for.

usage: corpus_test.py ODORI SOURCE_DIR [CORPUS_DIR]   (empty or absent: $ODORI_CORPUS, else
       SOURCE_DIR/../shared/corpus)
"""

import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

ODORI, SOURCE = sys.argv[1], sys.argv[2]
DATA = os.path.join(SOURCE, "data")
SPACE_CONFIG = os.path.join(DATA, "spaces", "nao_tibetan_tap.json")
NAO_URDF = os.path.join(DATA, "robots", "nao", "nao.urdf")
CORPUS = os.path.abspath((sys.argv[3] if len(sys.argv) > 3 else "") or os.environ.get("ODORI_CORPUS")
                         or os.path.join(SOURCE, "..", "shared", "corpus"))

failures = []
checked = 0


def fail(path, message):
    failures.append(f"{os.path.relpath(path, CORPUS)}: {message}")
    print(f"  FAIL {os.path.relpath(path, CORPUS)}: {message}", flush=True)


def run(*args, timeout=900):
    """Runs odori; returns (exit code, stdout, stderr)."""
    p = subprocess.run([ODORI, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def new_space(work):
    os.makedirs(work, exist_ok=True)
    db = os.path.join(work, "space.sqlite")
    code, out, err = run("space", "init", "--db", db, "--config", SPACE_CONFIG)
    if code != 0:
        sys.exit(f"corpus_test: could not create a space: {err}")
    return db


# --- odori's NAO, read here without odori ---------------------------------------------------------

def nao_limits():
    """Joint -> (lower, upper) in robot units (rad; the hands' opening 0..1)."""
    limits = {}
    for joint in ET.parse(NAO_URDF).getroot().iter("joint"):
        limit = joint.find("limit")
        if joint.get("type") in ("revolute", "prismatic") and limit is not None:
            limits[joint.get("name")] = (float(limit.get("lower")), float(limit.get("upper")))
    return limits


def motion_excesses(path, limits):
    """Per NAO joint of a Webots .motion, the excess of each value past the joint's limits, in
    degrees (percent for hands). Webots' phalanx motors drive their hand (their mean)."""
    with open(path, newline="") as f:
        lines = [line.rstrip("\r\n") for line in f]
    header = lines[0].split(",")[2:]
    excess = {}
    for line in lines[1:]:
        if not line.strip():
            break
        fields = line.split(",")[2:]
        values = {}
        for name, text in zip(header, fields):
            if text.strip() == "*":
                continue
            joint = re.sub(r"^([LR])Phalanx\d+$", r"\1Hand", name.strip())
            values.setdefault(joint, []).append(float(text))
        for joint, vs in values.items():
            if joint not in limits:
                continue
            v = sum(vs) / len(vs)
            lower, upper = limits[joint]
            scale = 100.0 if joint.endswith("Hand") else 180.0 / math.pi
            excess.setdefault(joint, []).append(max(lower - v, v - upper, 0.0) * scale)
    return excess


# --- pictures -------------------------------------------------------------------------------------

def png_pixels(path):
    """(width, height, channels, rows of bytes) of an 8-bit, non-interlaced PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace:
                raise ValueError("only 8-bit non-interlaced PNGs are read here")
            channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def robot_share(path):
    """Share of the picture's pixels that are dark enough to be the robot or its shadow: the sky
    and the floor with its grid are lighter than that (their darkest channel stays above 185 in
    odori's pictures). The caption strip at the bottom is left out."""
    width, height, channels, rows = png_pixels(path)
    top = int(height * 0.9)
    dark = sum(1 for y in range(top) for x in range(width)
               if max(rows[y][x * channels:x * channels + 3]) < 170)
    return dark / (width * top)


# --- the checks, by kind of file ------------------------------------------------------------------

def check_motion(path, work):
    db = new_space(work)
    code, out, err = run("space", "learn", "--db", db, path)
    if code != 0:
        return fail(path, f"odori space learn refused it: {err.strip()}")
    if not re.search(r"^learned .*: L1 \+\d+ L2 \+\d+ L3 \+\d+ elements", out, re.M):
        return fail(path, f"no 'learned' line in:\n{out}")
    added = sum(int(n) for n in re.findall(r"L\d \+(\d+)", out))
    if added == 0:
        return fail(path, "learned no element")
    reported = {}
    for joint, count, total, by in re.findall(
            r"clamped (\w+): (\d+) of (\d+) values clamped, by up to ([\d.]+)", out):
        reported[joint] = (int(count), float(by))
    excess = motion_excesses(path, nao_limits())
    # RHipYawPitch follows LHipYawPitch on NAO: its own column is replaced, not clamped.
    excess.pop("RHipYawPitch", None)
    for joint, values in excess.items():
        worst = max(values)
        if worst > 0.02 and joint not in reported:
            fail(path, f"{joint} goes {worst:.2f} deg past NAO's limit, but no clamp is reported")
        elif joint in reported:
            count, by = reported[joint]
            clearly = sum(1 for e in values if e > 0.02)
            at_all = sum(1 for e in values if e > 0.0)
            if not clearly <= count <= at_all:
                fail(path, f"{joint}: {count} values reported clamped, but {clearly}-{at_all} are past the limit")
            if abs(by - worst) > 0.02:
                fail(path, f"{joint}: clamped by up to {by} deg reported, the file goes {worst:.2f} deg past")
    for joint in reported:
        if max(excess.get(joint, [0.0])) <= 0.0:
            fail(path, f"{joint} is reported clamped, but every value is within NAO's limits")
    # A file within NAO's limits learns under --strict too, values on a limit included.
    if all(max(v) <= 0.0 for v in excess.values()):
        code, out, err = run("space", "learn", "--strict", "--db", new_space(os.path.join(work, "strict")), path)
        if code != 0:
            fail(path, f"within NAO's limits, yet refused by --strict: {err.strip()}")
    print(f"  ok   {os.path.basename(path)}: +{added} elements, {len(reported)} joints clamped")


def check_choregraphe(path, work):
    db = new_space(work)
    code, out, err = run("space", "learn", "--db", db, path)
    if code != 0:
        return fail(path, f"odori space learn refused it: {err.strip()}")
    routines = int(re.search(r"\+(\d+) routines", out).group(1)) if "routines" in out else 0
    if routines == 0:
        return fail(path, f"no routine learned:\n{out}")
    print(f"  ok   {os.path.basename(path)}: {routines} routines")


def bvh_seconds(path):
    frames = frame_time = None
    with open(path) as f:
        for line in f:
            if line.strip().startswith("Frames:"):
                frames = int(line.split(":")[1])
            elif line.strip().startswith("Frame Time:"):
                frame_time = float(line.split(":")[1])
                break
    return (frames - 1) * frame_time


def check_capture(path, work):
    db = new_space(work)
    report_dir = os.path.join(work, "report")
    name = re.sub(r"[^A-Za-z0-9]+", "-", os.path.splitext(os.path.basename(path))[0]).strip("-")
    code, out, err = run("observe", "--db", db, path, "--name", name, "--report", report_dir)
    if code != 0:
        return fail(path, f"odori observe (no music) refused it: {err.strip()}")
    with open(os.path.join(report_dir, "report.json")) as f:
        report = json.load(f)
    if "rhythm: the motion's (no music given)" not in out:
        fail(path, "the report does not say the motion's own rhythm was used")
    times = [k["time"] for k in report["keyposes"]]
    keyposes, seconds = len(times), bvh_seconds(path)
    if keyposes < seconds / 4.0:
        return fail(path, f"{keyposes} keyposes in {seconds:.1f} s of motion: fewer than one per 4 s")
    edges = [0.0] + times + [seconds]
    gap = max(b - a for a, b in zip(edges, edges[1:]))
    if gap > 4.0 + 1e-6:
        fail(path, f"{gap:.1f} s without a keypose")
    code, out, err = run("play", "--db", db, name, "--json", "--fail-on-fall")
    if code not in (0, 3):
        return fail(path, f"odori play could not dance routine '{name}': {err.strip()}")
    played = json.loads(out)
    if code == 3 or played.get("fell"):
        return fail(path, f"the routine of its {keyposes} keyposes falls in Bullet at {played.get('fall_time')} s")
    print(f"  ok   {os.path.basename(path)}: {keyposes} keyposes in {seconds:.1f} s, danced without a fall")


def robot_info(urdf):
    code, out, err = run("robot", "info", urdf)
    if code != 0:
        return None, err
    mass = float(re.search(r"mass ([\d.]+) kg", out).group(1))
    frames = {m.group(1): tuple(float(v) for v in m.group(2, 3, 4))
              for m in re.finditer(r"^\s+(\w+)\s+(-?[\d.]+)\s+(-?[\d.]+)\s+(-?[\d.]+) m$", out, re.M)}
    return (mass, frames), err


def check_robot(path, work):
    picture = os.path.join(work, "robot.png")
    code, out, err = run("render", "pose", path, "-o", picture)
    if code != 0:
        return fail(path, f"odori render pose failed: {err.strip()}")
    notes = [line for line in err.splitlines() if line.strip()]
    if len(notes) > 2:
        fail(path, f"render prints {len(notes)} lines of notes, not a summary:\n" + "\n".join(notes[:5]))
    share = robot_share(picture)
    if share < 0.01:
        fail(path, f"the picture shows almost nothing of a robot ({share:.1%} of its pixels)")
    info, err = robot_info(path)
    if info is None:
        return fail(path, f"odori robot info failed: {err.strip()}")
    ours, _ = robot_info(NAO_URDF)
    mass, frames = info
    if "Head" in ours[1] and any(k.endswith("sole") for k in frames):  # a NAO: held to odori's own
        if abs(mass - ours[0]) > 0.0005:
            fail(path, f"mass {mass} kg, odori's NAO has {ours[0]} kg")
        for frame in ("l_sole", "r_sole"):
            if frame not in frames:
                fail(path, f"no {frame} frame")
            elif max(abs(a - b) for a, b in zip(frames[frame], ours[1][frame])) > 0.001:
                fail(path, f"{frame} at {frames[frame]}, odori's NAO has it at {ours[1][frame]}")
    print(f"  ok   {os.path.basename(path)}: drawn ({share:.0%} of the picture), mass {mass} kg")


def main():
    global checked
    if not os.path.isdir(CORPUS):
        print(f"corpus_test: FAIL: the corpus is not at {CORPUS} (it lives beside the checkout, "
              "as ../shared/corpus; set ODORI_CORPUS to where it is)")
        return 1
    print(f"corpus_test: {CORPUS}")
    for root, dirs, files in os.walk(CORPUS):
        dirs.sort()
        projects = [d for d in dirs if any(f.endswith(".pml") for f in os.listdir(os.path.join(root, d)))]
        for d in projects:  # a Choregraphe project folder is one item
            dirs.remove(d)
            with tempfile.TemporaryDirectory() as work:
                check_choregraphe(os.path.join(root, d), work)
            checked += 1
        for name in sorted(files):
            path = os.path.join(root, name)
            kind = os.path.splitext(name)[1].lower()
            if kind == ".md":
                continue
            checks = {".motion": check_motion, ".xar": check_choregraphe, ".bvh": check_capture,
                      ".urdf": check_robot}
            if kind not in checks:
                fail(path, "no check for this kind of file: add one to tests/app/corpus_test.py")
                continue
            with tempfile.TemporaryDirectory() as work:
                try:
                    checks[kind](path, work)
                except Exception as e:  # a check that breaks names its file, the others still run
                    fail(path, f"the check broke: {type(e).__name__}: {e}")
            checked += 1
    if failures:
        print(f"corpus_test: {len(failures)} failures in {checked} files:")
        for f in failures:
            print(f"  {f}")
        return 1
    print(f"corpus_test: {checked} files, every one as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
