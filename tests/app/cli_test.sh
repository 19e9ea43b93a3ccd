#!/usr/bin/env bash
# The odori command line as a user meets it: real binary, real database files, exit codes and
# messages. Usage: cli_test.sh <odori binary> <data dir> [<shared corpus dir>]
set -u
odori=$1
data=$2
corpus=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/cli_checks.sh"

db=$work/odori.sqlite
check "help" "$odori" --help
says "help lists space" "space"
check "space help" "$odori" space imagine --help
says "imagine help" "--joints"
fails "unknown subcommand" "bogus" "$odori" bogus

check "demo" "$odori" space demo --db "$db" --data "$data"
says "demo learned" "L1 +3 L2 +4 L3 +4"
says "demo imagined L1" "new 535"
says "demo paper figure" "paper 986"
check "demo again" "$odori" space demo --db "$db" --data "$data"
says "demo idempotent" "+0 elements"

bad=$work/bad.motion
printf '#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch\n00:00:000,Pose1,0.1,0.1\n00:00:500,Pose2,0.1,2.5\n' >"$bad"
cp "$db" "$work/before.sqlite"
fails "bad demonstration" "bad.motion:3 (Pose2), HeadPitch: 2.5 is outside the joint limits" \
  "$odori" space learn --db "$db" "$data/demos/tibetan_tap/tap_phrase_a.json" "$bad"
check "show after bad input" "$odori" space show --db "$db"
says "nothing written" "learned 5      imagined 535"
fails "missing file" "cannot open demonstration file" "$odori" space learn --db "$db" "$work/none.json"

check "export motion" "$odori" space export-routine --db "$db" tap-phrase-a --format motion -o "$work/r.motion"
check "motion header" grep -q '^#WEBOTS_MOTION,V1.0,HeadYaw' "$work/r.motion"
check "export naoqi" "$odori" space export-routine --db "$db" tap-phrase-a --format naoqi -o "$work/play.py"
check "naoqi script compiles" /usr/bin/python3 -m py_compile "$work/play.py"
fails "unknown routine" "no routine 'nope'" "$odori" space export-routine --db "$db" nope -o "$work/x.motion"

check "export space" "$odori" space export --db "$db" -o "$work/space.json"
check "import space" "$odori" space import --db "$work/copy.sqlite" "$work/space.json"
says "import counts" "7214 elements"
fails "import twice" "exists already" "$odori" space import --db "$work/copy.sqlite" "$work/space.json"

check "two-joint dry run" "$odori" space imagine --db "$db" --joints 2 --limb L1 --dry-run
says "two-joint L1" "L1"

check "render posture" "$odori" render posture --db "$db" 13 -o "$work/p.png" --view three-quarter
check "png written" test -s "$work/p.png"
check "png signature" bash -c "head -c 8 '$work/p.png' | od -An -tx1 | grep -q '89 50 4e 47'"
check "render sheet webp" "$odori" render posture --db "$db" 14 -o "$work/s.webp" --sheet --size 960x400
check "render element" "$odori" render element --db "$db" 600 -o "$work/e.jpg"
says "element caption" "wrote"
fails "unknown format" "unknown image format" "$odori" render posture --db "$db" 13 -o "$work/p.bmp"
fails "unwritable path" "cannot write" "$odori" render posture --db "$db" 13 -o "$work/nowhere/p.png"
check "no partial file" test ! -e "$work/nowhere"
fails "size too small" "256x256 to 1920x1080" "$odori" render posture --db "$db" 13 -o "$work/p.png" --size 100x100
fails "unknown posture" "not in space" "$odori" render posture --db "$db" 999999 -o "$work/p.png"
check "render routine mp4" "$odori" render routine --db "$db" tap-phrase-a -o "$work/tap.mp4" --fps 10
check "mp4 written" test -s "$work/tap.mp4"
check "render routine webp" "$odori" render routine --db "$db" tap_phrase_b -o "$work/tap.webp" --fps 5 --size 320x256
fails "routine to png" "renders to .mp4 or .webp" "$odori" render routine --db "$db" tap-phrase-a -o "$work/tap.png"
check "contact sheet" "$odori" render sheet --db "$db" --limb L1 --origin imagined --limit 6 --cols 3 -o "$work/sheet.png"
says "sheet count" "6 pictures"
check "sheet of postures" "$odori" render sheet --db "$db" --postures 13,14,15 -o "$work/postures.jpg"
fails "empty sheet" "nothing to show" "$odori" render sheet --db "$db" -o "$work/none.png"
check "render pose" "$odori" render pose "$data/robots/nao/nao.urdf" --set LShoulderPitch=-90 -o "$work/pose.png"
fails "pose out of limits" "LElbowRoll" "$odori" render pose "$data/robots/nao/nao.urdf" --set LElbowRoll=10 -o "$work/pose.png"

check "play" "$odori" play --db "$db" tap_phrase_b --report "$work/play.json" --plot "$work/margins.png"
says "play summary" "stayed up"
says "play compensation" "ZMP"
check "report is json" /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['odori_playback_report'] == 1 and r['result']['fell'] is False and r['plan']['samples'] > 0" "$work/play.json"
check "plot written" test -s "$work/margins.png"
check "play json" bash -c "\"\$0\" play --db \"\$1\" tap_phrase_b --json --tail 0 --bpm 90 --no-static --no-dynamic >\"\$2\"" "$odori" "$db" "$work/stdout.json"
check "json on stdout" /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['plan']['zmp_compensation']['iterations'] == 0" "$work/stdout.json"
check "play video" "$odori" play --db "$db" tap_phrase_b --video "$work/sim.mp4" --size 320x256 --fps 10 --tail 0
check "video written" test -s "$work/sim.mp4"
printf '0.0 0.6\n1.2, 1.8 # the last beats\n2.4\n' >"$work/beats.txt"
check "play on beats" "$odori" play --db "$db" tap_phrase_b --beats "$work/beats.txt" --beats-per-step 2 --tail 0
printf '0.0 0.6\n1.2 one\n' >"$work/badbeats.txt"
fails "bad beats" "badbeats.txt:2: 'one' is not a time" "$odori" play --db "$db" tap_phrase_b --beats "$work/badbeats.txt"
fails "too few beats" "need 9 beats" "$odori" play --db "$db" tap_phrase_b --beats "$work/beats.txt" --beats-per-step 4
fails "unknown routine to play" "no routine 'nope'" "$odori" play --db "$db" nope
fails "plot not png" "the plot is a .png" "$odori" play --db "$db" tap_phrase_b --plot "$work/m.jpg"
fails "video not mp4" "renders to .mp4 or .webp" "$odori" play --db "$db" tap_phrase_b --video "$work/v.avi"
fails "bad tempo" "--bpm" "$odori" play --db "$db" tap_phrase_b --bpm 1000

# A robot with meshes: one beside its URDF, one in a package found through --mesh-path or
# ROS_PACKAGE_PATH.
stl_cube() {  # stl_cube <half size>: an ASCII STL cube centred on the origin, 12 triangles
  awk -v h="$1" 'BEGIN {
    print "solid cube"
    # Each face: a fixed axis and side, then two triangles over the other two axes.
    split("0 0 1 1 0 1 1 0", u, " "); split("0 1 1 0 0 1 0 1", v, " ")
    for (axis = 0; axis < 3; ++axis) for (side = -1; side <= 1; side += 2) {
      for (t = 0; t < 2; ++t) {
        print " facet normal 0 0 0"; print "  outer loop"
        for (k = 0; k < 3; ++k) {
          i = (t == 0 ? k : (k == 0 ? 0 : k + 1)) + 1
          p[axis] = side * h; p[(axis + 1) % 3] = (2 * u[i] - 1) * h; p[(axis + 2) % 3] = (2 * v[i] - 1) * h
          printf "   vertex %g %g %g\n", p[0], p[1], p[2]
        }
        print "  endloop"; print " endfacet"
      }
    }
    print "endsolid cube"
  }'
}
mkdir -p "$work/bot/meshes" "$work/pkgs/bot_meshes"
stl_cube 0.1 >"$work/bot/meshes/cube.stl"
stl_cube 0.05 >"$work/pkgs/bot_meshes/top.stl"
bot=$work/bot/meshbot.urdf
cat >"$bot" <<'URDF'
<?xml version="1.0"?>
<robot name="meshbot">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><geometry><mesh filename="meshes/cube.stl"/></geometry></visual></link>
  <link name="top"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><geometry><mesh filename="package://bot_meshes/top.stl"/></geometry></visual></link>
  <joint name="neck" type="revolute"><parent link="base"/><child link="top"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
URDF
check "mesh robot, package missing" env -u ROS_PACKAGE_PATH "$odori" render pose "$bot" -o "$work/mesh.png"
cp "$work/err" "$work/mesh.err"
check "missing meshes in one line" test "$(grep -c 'warning' "$work/mesh.err")" -eq 1
check "summary line" grep -qF "1 of 2 mesh files not found (package://bot_meshes/top.stl; searched: the URDF's folder" "$work/mesh.err"
check "summary stand-ins" grep -qF "drawing collision shapes for 0 links and a skeleton for 1" "$work/mesh.err"
check "note names the package" grep -qF "give --mesh-path DIR with DIR holding bot_meshes/" "$work/mesh.err"
check "mesh robot with --mesh-path" env -u ROS_PACKAGE_PATH "$odori" render pose "$bot" --mesh-path "$work/pkgs" -o "$work/mesh.png" --set neck=30
cp "$work/err" "$work/mesh.err"
check "every mesh found: no warning" test ! -s "$work/mesh.err"
check "mesh png written" test -s "$work/mesh.png"
check "robot info through ROS_PACKAGE_PATH" env ROS_PACKAGE_PATH="$work/nowhere:$work/pkgs" "$odori" robot info "$bot"
says "robot info counts meshes" "meshes: 2 files, 2 read (24 triangles), 0 not found"
check "robot info, package missing" env -u ROS_PACKAGE_PATH "$odori" robot info "$bot"
says "robot info stand-ins" "as a skeleton 1"
fails "--mesh-path must exist" "--mesh-path" "$odori" robot info "$bot" --mesh-path "$work/nowhere"
# A stored space's robot rebuilt with --mesh-path draws the same (odori's NAO has no meshes).
check "render posture with --mesh-path" "$odori" render posture --db "$db" 13 -o "$work/p_mesh.png" --view three-quarter --mesh-path "$work/pkgs"
check "same picture" cmp "$work/p.png" "$work/p_mesh.png"

# The NAO URDF ROS users load (meshes not included): drawn as a skeleton, NAO's mass.
if [ -n "$corpus" ] && [ -f "$corpus/robots/nao_ros_v50.urdf" ]; then
  ros=$corpus/robots/nao_ros_v50.urdf
  check "ros nao renders" env -u ROS_PACKAGE_PATH "$odori" render pose "$ros" -o "$work/ros.png" --set LShoulderPitch=-60
  cp "$work/err" "$work/ros.err"
  check "ros nao: one summary line" test "$(grep -c 'warning' "$work/ros.err")" -eq 1
  check "ros nao: meshes missing" grep -qE "([0-9]+) of \1 mesh files not found" "$work/ros.err"
  check "ros nao: skeleton" grep -qF "drawing collision shapes for 0 links and a skeleton for" "$work/ros.err"
  check "ros nao png" test -s "$work/ros.png"
  check "ros nao info" env -u ROS_PACKAGE_PATH "$odori" robot info "$ros"
  says "ros nao mass" "mass 5.3054"
  says "ros nao sole" "l_sole"
else
  echo "skipped: no shared corpus beside the checkout"
fi

printf 'garbage that is not sqlite, long enough to hold a header page...' >"$work/junk.sqlite"
fails "corrupt database" "left untouched" "$odori" space show --db "$work/junk.sqlite"

check "robot info" "$odori" robot info "$data/robots/nao/nao.urdf" --coupling-limits "$data/robots/nao/coupling_limits.json"
says "robot mass" "mass 5.30535 kg"
fails "malformed urdf" "malformed URDF" "$odori" robot info "$bad"

summary
