#!/usr/bin/env bash
# `odori observe` as a user meets it: synthetic capture and music files, a real database, the
# report files, and bad input that leaves the space as it was; with music, with music the dancer
# did not dance to, and without; and the real captures of the corpus (when it is there, beside
# the checkout), which come without their music, observed and danced in Bullet without a fall.
# Usage: observe_test.sh <odori binary> <make_observation_material binary> <data dir> [corpus dir]
set -u
odori=$(realpath "$1")
material=$(realpath "$2")
data=$(realpath "$3")
corpus=${4:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/cli_checks.sh"
m=$work/material
"$material" "$m"
db=$work/odori.sqlite
cd "$work" || exit 1

check "init" "$odori" space init --db "$db" --config "$data/spaces/nao_tibetan_tap.json"
check "observe" "$odori" observe --db "$db" "$m/dancer.bvh" --music "$m/clicks.wav"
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
'
for png in timeline keyposes; do
  check "$png.png is a PNG" bash -c "head -c 8 dancer-observed/$png.png | od -An -tx1 | grep -q '89 50 4e 47'"
done
check "routine exports" "$odori" space export-routine --db "$db" dancer --format motion -o "$work/dancer.motion"
check "routine on the beats" grep -qE '^00:02:7[2-7][0-9],dancer/keypose 1 \(beat 4; frame 21[0-9]; STAND\),' "$work/dancer.motion"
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
sed 's/JOINT Head$/JOINT Skull/' "$m/dancer.bvh" >"$work/headless.bvh"
fails "unmappable skeleton" "head (Head)" "$odori" observe --db "$db" "$work/headless.bvh" --music "$m/clicks.wav"
printf '{"hips": "Hips", "head": "Skull"}' >"$work/map.json"
fails "incomplete skeleton map" "neck" "$odori" observe --db "$db" "$work/headless.bvh" --music "$m/clicks.wav" --skeleton-map "$work/map.json"
check "space unchanged" cmp -s <(sqlite3 "$db" .dump) <(sqlite3 "$work/before.sqlite" .dump)

# The corpus: real captures without their music. Each gives a keypose at least every 4 s of
# motion and a routine that stays up in Bullet. The CMU capture's names fit no scheme yet.
if [ -n "$corpus" ] && [ -d "$corpus/bvh" ]; then
  cat >"$work/cmu_map.json" <<'MAP'
{"hips": "Hips", "neck": "Neck", "head": "Head",
 "left_upper_arm": "LeftShoulder", "left_forearm": "LeftElbow", "left_hand": "LeftWrist",
 "right_upper_arm": "RightShoulder", "right_forearm": "RightElbow", "right_hand": "RightWrist",
 "left_thigh": "LeftHip", "left_shin": "LeftKnee", "left_foot": "LeftAnkle",
 "right_thigh": "RightHip", "right_shin": "RightKnee", "right_foot": "RightAnkle"}
MAP
  cdb=$work/corpus.sqlite
  check "corpus init" "$odori" space init --db "$cdb" --config "$data/spaces/nao_tibetan_tap.json"
  for bvh in "$corpus"/bvh/*.bvh; do
    name=$(basename "$bvh" .bvh)
    map=()
    [ "$name" = cmu_131_01 ] && map=(--skeleton-map "$work/cmu_map.json")
    check "corpus $name observed" "$odori" observe --db "$cdb" "$bvh" "${map[@]}" --report "$work/$name"
    says "corpus $name on its own rhythm" "rhythm: the motion's (no music given)"
    check "corpus $name: a keypose every 4 s" /usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
times = [k["time"] for k in r["keyposes"]]
assert len(times) >= r["duration"] / 4, (len(times), r["duration"])
edges = [0.0] + times + [r["duration"]]
assert max(b - a for a, b in zip(edges, edges[1:])) <= 4.0 + 1e-6, edges
' "$work/$name/report.json"
    check "corpus $name dances" "$odori" play --db "$cdb" "$name" --fail-on-fall
    says "corpus $name stays up" "stayed up"
  done
else
  echo "no corpus beside the checkout ($corpus): its captures are not observed"
fi

summary
