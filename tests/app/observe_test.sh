#!/usr/bin/env bash
# `odori observe` as a user meets it: synthetic capture and music files, a real database, the
# report files, and bad input that leaves the space as it was; with music, with music the dancer
# did not dance to, and without. (The corpus's real captures are tests/app/corpus_test.py's.)
# Usage: observe_test.sh <odori binary> <make_observation_material binary> <data dir>
set -u
odori=$(realpath "$1")
material=$(realpath "$2")
data=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/cli_checks.sh"
says_line() {  # says_line <label> <extended regex>: a line of the last command's stdout matches
  if grep -qE -- "$2" "$work/out"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL: $1: no stdout line matches '$2'"; cat "$work/out"; fi
}
m=$work/material
"$material" "$m"
db=$work/odori.sqlite
cd "$work" || exit 1

check "init" "$odori" space init --db "$db" --config "$data/spaces/nao_tibetan_tap.json"
check "observe" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/clicks.wav"
says_line "skeleton by names" '^  left arm +upper arm LeftArm, forearm LeftForeArm, hand LeftHand +named \(MotionBuilder/Mixamo\)$'
says "tempo" "tempo 120.0 BPM"
says "music followed" "rhythm: the music's (6 of 6 pauses fell on its beats"
says "keyposes" "6 keyposes:"
says "squat" "SQUAT"
says "step" "L-STEP"
says "learned with a routine" "6 postures, 1 routine"
says "stored" "+1 demonstrations"
check "report json" /usr/bin/python3 -c '
import json, sys
r = json.load(open("dancer-observed/report.json"))
assert abs(r["tempo_bpm"] - 120) < 1, r["tempo_bpm"]
times = [k["time"] for k in r["keyposes"]]
assert len(times) == 6 and all(abs(t - p) < 0.03 for t, p in zip(times, [1.75, 3.75, 5.25, 7.25, 8.75, 10.75])), times
assert {"SQUAT", "L-STEP"} <= {t["task"] for t in r["leg_tasks"]}
assert r["learned"]["routine"] == "dancer" and r["learned"]["postures"] == 6
assert "HeadYaw" in r["keyposes"][0]["joints_deg"]
assert r["skeleton"]["reference_pose"] == "rest", r["skeleton"]
roles = r["skeleton"]["roles"]
assert len(roles) == 15 and roles["left_forearm"] == {"joint": "LeftForeArm", "found_by": "named (MotionBuilder/Mixamo)"}, roles
'
for png in timeline keyposes; do
  check "$png.png is a PNG" bash -c "head -c 8 dancer-observed/$png.png | od -An -tx1 | grep -q '89 50 4e 47'"
done
check "routine's keyposes export" "$odori" space export-routine --db "$db" dancer --keyposes --format motion -o "$work/dancer.motion"
check "routine on the beats" grep -qE '^00:02:7[2-7][0-9],dancer/keypose 1 \(beat 4; frame 21[0-9]; STAND\),' "$work/dancer.motion"
check "routine exports as danced" "$odori" space export-routine --db "$db" dancer --format motion -o "$work/dancer-played.motion"
says "checked in Bullet" "Bullet playback: "
says "sampled" "frames at 25 Hz) as Webots .motion"
check "observe again" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/clicks.wav" --no-report
says "idempotent" "already in the space"
check "dry run" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/band.wav" --dry-run --report "$work/band"
says "dry run writes nothing" "left as it was"
check "dry run report" test -f "$work/band/report.json"
check "mp3 music" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/band.mp3" --dry-run --report "$work/mp3"
says "mp3 music followed" "rhythm: the music's (6 of 6 pauses fell on its beats"
check "mp3 report json" /usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
assert r["music"].endswith("band.mp3") and r["rhythm"]["source"] == "music", r["rhythm"]
assert abs(r["tempo_bpm"] - 120) < 1, r["tempo_bpm"]
times = [k["time"] for k in r["keyposes"]]
assert all(any(abs(t - p) < 0.1 for t in times) for p in [1.75, 3.75, 5.25, 7.25, 8.75, 10.75]), times
' "$work/mp3/report.json"

# Without music: the motion's own rhythm, the keyposes on its pauses, a routine that dances.
check "observe without music" "$odori" observe --db "$db" "$m/dancer.bvh" --name alone --report "$work/alone"
says "the motion's rhythm" "rhythm: the motion's (no music given)"
says "no music" "no music"
says "alone keyposes" "6 keyposes:"
says "alone routine" "the keyposes on the motion's beats are routine 'alone'"
check "alone report json" /usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
assert r["music"] is None, r["music"]
rhythm = r["rhythm"]
assert rhythm["source"] == "motion" and rhythm["reason"] == "no music given" and not rhythm["music_given"], rhythm
assert abs(rhythm["motion"]["tempo_bpm"] - 120) < 1.5 and r["tempo_bpm"] == rhythm["motion"]["tempo_bpm"], rhythm
times = [k["time"] for k in r["keyposes"]]
assert len(times) == 6 and all(abs(t - p) < 0.04 for t, p in zip(times, [1.75, 3.75, 5.25, 7.25, 8.75, 10.75])), times
assert r["learned"]["routine"] == "alone"
' "$work/alone/report.json"
for png in timeline keyposes; do
  check "alone $png.png is a PNG" bash -c "head -c 8 $work/alone/$png.png | od -An -tx1 | grep -q '89 50 4e 47'"
done
check "alone dances" "$odori" play --db "$db" alone --fail-on-fall
says "alone stays up" "stayed up"

# The routine danced to its music, on video with the music as sound: read back by FFmpeg's own
# tools, as a player would. The video starts on the first keypose's beat, so the music's clicks
# (one per beat at 120 BPM) fall every half second of the video from its start.
media_check() {  # media_check <file> <video codec> <audio codec>: streams, durations, clicks
  /usr/bin/python3 - "$@" <<'PY'
import json, struct, subprocess, sys
path, vcodec, acodec = sys.argv[1:4]
probe = json.loads(subprocess.run(["ffprobe", "-v", "error", "-count_packets", "-show_entries",
    "stream=codec_type,codec_name,nb_read_packets:format=duration", "-of", "json", path],
    check=True, capture_output=True).stdout)
kinds = {s["codec_type"]: s for s in probe["streams"]}
assert kinds["video"]["codec_name"] == vcodec and kinds["audio"]["codec_name"] == acodec, probe
frames = int(kinds["video"]["nb_read_packets"])
pcm = subprocess.run(["ffmpeg", "-v", "error", "-i", path, "-f", "f32le", "-ac", "1", "-ar", "8000",
    "-"], check=True, capture_output=True).stdout
sound = struct.unpack("<%df" % (len(pcm) // 4), pcm)
seconds = len(sound) / 8000.0
assert abs(seconds - frames / 10.0) < 0.05, (seconds, frames)
peak = max(abs(x) for x in sound)
onsets, quiet_until = [], 0
for i, x in enumerate(sound):
    if abs(x) > 0.5 * peak:
        if i >= quiet_until:
            onsets.append(i / 8000.0)
        quiet_until = i + 800
assert len(onsets) >= 4, onsets
off = [abs(t - 0.5 * round(t / 0.5)) for t in onsets]
assert max(off) < 0.03, onsets
PY
}
check "dance to its music" "$odori" play --db "$db" dancer --video "$work/dancer.mp4" --music "$m/clicks.wav" --size 320x256 --fps 10 --tail 0.5
says "keyposes on the music" "keyposes on the beats of"
says "video with the music" "with the music from its first beat"
check "mp4: H.264 and AAC, the music on the beats" media_check "$work/dancer.mp4" h264 aac
check "render routine with music" "$odori" render routine --db "$db" dancer -o "$work/dancer.webm" --music "$m/clicks.wav" --size 320x256 --fps 10
check "webm: VP9 and Opus, the music on the beats" media_check "$work/dancer.webm" vp9 opus
fails "webp has no sound" "no sound" "$odori" render routine --db "$db" dancer -o "$work/dancer.webp" --music "$m/clicks.wav" --fps 5
check "no partial webp" test ! -e "$work/dancer.webp"
fails "music and tempo" "--bpm" "$odori" play --db "$db" dancer --music "$m/clicks.wav" --bpm 100
check "export on the music's beats" "$odori" space export-routine --db "$db" dancer --format naoqi --music "$m/clicks.wav" -o "$work/dancer.py"
check "the script says which beats" grep -q "on the beats of $m/clicks.wav" "$work/dancer.py"
fails "too few beats in the music" "beats tracked in the music $m/clicks.wav:" "$odori" play --db "$db" dancer --music "$m/clicks.wav" --beats-per-step 64
printf "not audio at all" >"$work/notmusic.wav"
fails "music unreadable" "--music $work/notmusic.wav" "$odori" play --db "$db" dancer --music "$work/notmusic.wav"

# Music the dancer did not dance to: said so, with the counts, and the motion's rhythm used.
check "observe off the beat" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/offbeat.wav" --dry-run --report "$work/offbeat"
says "both tempi" "the music's tempo 1"
says "music not followed" "rhythm: the motion's (music given, but only 0 of 6 pauses fell on its beats"
says "offbeat keyposes" "6 keyposes:"
check "offbeat report json" /usr/bin/python3 -c '
import json, sys
rhythm = json.load(open(sys.argv[1]))["rhythm"]
assert rhythm["source"] == "motion" and rhythm["music_given"], rhythm
assert rhythm["pauses"] == 6 and rhythm["pauses_on_music_beats"] == 0, rhythm
assert 0 < rhythm["share_by_chance"] < rhythm["share_needed"] <= 1, rhythm
assert abs(rhythm["music"]["tempo_bpm"] - 120) < 1 and abs(rhythm["motion"]["tempo_bpm"] - 120) < 1.5, rhythm
assert rhythm["reason"].startswith("music given, but only 0 of 6 pauses"), rhythm["reason"]
' "$work/offbeat/report.json"

# Bad input: a clear message, and the space as it was.
cp "$db" "$work/before.sqlite"
head -n 120 "$m/dancer.bvh" >"$work/cut.bvh"
fails "truncated capture" "cut.bvh" "$odori" observe --db "$db" "$work/cut.bvh" --music "$m/clicks.wav"
sed 's/^Frame Time: .*/Frame Time: fast/' "$m/dancer.bvh" >"$work/badtime.bvh"
fails "bad frame time" "badtime.bvh:" "$odori" observe --db "$db" "$work/badtime.bvh" --music "$m/clicks.wav"
fails "silent music" "is silent" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/silent.wav"
: >"$work/empty.wav"
fails "empty music file" "cannot read audio" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$work/empty.wav"
printf 'not audio at all' >"$work/noise.wav"
fails "not audio" "cannot read audio" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$work/noise.wav"
# Every joint renamed (j1, j2, ...): the roles come from the skeleton's shape, the dance is the same.
awk '$1 == "ROOT" || $1 == "JOINT" { $2 = "j" n++ } { print }' "$m/dancer.bvh" >"$work/renamed.bvh"
check "renamed skeleton" "$odori" observe --db "$db" "$work/renamed.bvh" --music "$m/clicks.wav" --dry-run --report "$work/renamed"
says_line "renamed: roles by topology" '^  trunk +hips j0, neck j2, head j3 +topology$'
says_line "renamed: arms by topology" '^  left arm +upper arm j4, forearm j5, hand j6 +topology$'
says "renamed: same keyposes" "6 keyposes:"
check "renamed report" /usr/bin/python3 -c '
import json, sys
roles = json.load(open(sys.argv[1]))["skeleton"]["roles"]
assert roles["right_thigh"] == {"joint": "j13", "found_by": "topology"}, roles
' "$work/renamed/report.json"
# A head no scheme names is found by its place; a map overrides any role, the rest found as ever.
sed 's/JOINT Head$/JOINT Skull/' "$m/dancer.bvh" >"$work/headless.bvh"
check "renamed head" "$odori" observe --db "$db" "$work/headless.bvh" --music "$m/clicks.wav" --dry-run --no-report
says "head by topology" "hips Hips (named (MotionBuilder/Mixamo)), neck Neck (named (MotionBuilder/Mixamo)), head Skull (topology)"
printf '{"neck": "Spine", "head": "Skull"}' >"$work/map.json"
check "partial skeleton map" "$odori" observe --db "$db" "$work/headless.bvh" --music "$m/clicks.wav" --dry-run --no-report --skeleton-map "$work/map.json"
says "your map" "neck Spine (your map), head Skull (your map)"

# Bad skeletons and maps: refused naming the role, and why.
printf '{"head": "Nose"}' >"$work/nose.json"
fails "map names a missing joint" "skeleton map, head: the capture has no joint 'Nose'" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/clicks.wav" --skeleton-map "$work/nose.json"
printf '{"tail": "Hips"}' >"$work/tail.json"
fails "map names no role" "skeleton map, tail: is not a role" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/clicks.wav" --skeleton-map "$work/tail.json"
printf '{"left_hand": "Spine"}' >"$work/upside.json"
fails "map out of order" "left_hand: 'Spine' (your map) is not below left_forearm 'LeftForeArm'" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/clicks.wav" --skeleton-map "$work/upside.json"
# Renamed, with a right foot a quarter as long as the left: no pair of legs to be seen.
awk '/OFFSET 0.000000 -40.000000 0/ && ++k == 4 { sub("-40", "-10") } { print }' "$work/renamed.bvh" >"$work/limping.bvh"
fails "unmappable skeleton" "cannot find hips, neck, head, left_upper_arm" "$odori" observe --db "$db" "$work/limping.bvh" --music "$m/clicks.wav"
fails "unmappable: why" "only one pair of mirrored chains" "$odori" observe --db "$db" "$work/limping.bvh" --music "$m/clicks.wav"
check "space unchanged" cmp -s <(sqlite3 "$db" .dump) <(sqlite3 "$work/before.sqlite" .dump)

summary
