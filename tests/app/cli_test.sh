#!/usr/bin/env bash
# The odori command line as a user meets it: real binary, real database files, exit codes and
# messages. Usage: cli_test.sh <odori binary> <data dir>
set -u
odori=$1
data=$2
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

# Values past a limit: refused under --strict (nothing written, byte for byte), else clamped
# onto the limit and reported per joint.
bad=$work/bad.motion
printf '#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch\n00:00:000,Pose1,0.1,0.1\n00:00:500,Pose2,0.1,2.5\n' >"$bad"
cp "$db" "$work/before.sqlite"
fails "strict refuses a value past a limit" "bad.motion:3 (Pose2), HeadPitch: 2.5 is outside the joint limits" \
  "$odori" space learn --strict --db "$db" "$data/demos/tibetan_tap/tap_phrase_a.json" "$bad"
check "nothing written after a refusal" cmp "$db" "$work/before.sqlite"
check "show after bad input" "$odori" space show --db "$db"
says "nothing written" "learned 5      imagined 535"
fails "missing file" "cannot open demonstration file" "$odori" space learn --db "$db" "$work/none.json"
fails "one unreadable file among several" "none.motion: cannot open demonstration file" \
  "$odori" space learn --db "$db" "$bad" "$work/none.motion"
check "nothing written when one file cannot be read" cmp "$db" "$work/before.sqlite"
printf '#WEBOTS_MOTION,V1.0,HeadYaw\n00:01:000,A,0.1\n00:00:500,B,0.2\n' >"$work/backwards.motion"
fails "decreasing times stay refused" "backwards.motion:3 (B), time: times must increase" \
  "$odori" space learn --db "$db" "$bad" "$work/backwards.motion"
printf '#WEBOTS_MOTION,V1.0,HeadYaw\n00:00:000,A,nan\n' >"$work/nan.motion"
fails "non-finite values stay refused" "nan.motion:2 (A), HeadYaw: value is not a finite number" \
  "$odori" space learn --db "$db" "$work/nan.motion"
check "nothing written after refusals" cmp "$db" "$work/before.sqlite"
cp "$db" "$work/lenient.sqlite"
check "a value past a limit is clamped" "$odori" space learn --db "$work/lenient.sqlite" "$bad"
says "clamping report" "clamped HeadPitch: 1 of 2 values clamped, by up to 114 deg"
printf '#WEBOTS_MOTION,V1.0,HipPitch,HeadYaw,HeadPitch,KneePitch\n00:00:000,A,0.2,0.5,0.1,0.1\n' >"$work/pepper.motion"
check "joints the robot lacks are skipped" "$odori" space learn --db "$work/lenient.sqlite" "$work/pepper.motion"
says "skipped joints reported" "skipped joints the robot lacks: HipPitch, KneePitch"
fails "strict refuses joints the robot lacks" "pepper.motion:1, column 3 (HipPitch): unknown joint 'HipPitch'" \
  "$odori" space learn --strict --db "$work/lenient.sqlite" "$work/pepper.motion"
check "export keeps provenance" "$odori" space export --db "$work/lenient.sqlite" -o "$work/lenient.json"
check "provenance in the export" /usr/bin/python3 -c "
import json, sys
demos = {d['name']: d for d in json.load(open(sys.argv[1]))['demonstrations']}
c = demos['bad']['clamped']
assert len(c) == 1 and c[0]['joint'] == 'HeadPitch' and c[0]['clamped'] == 1 and c[0]['values'] == 2, c
assert abs(c[0]['largest_excess'] - (2.5 * 57.29577951308232 - 29.49)) < 1e-6, c
assert demos['pepper']['skipped_joints'] == ['HipPitch', 'KneePitch'], demos['pepper']
" "$work/lenient.json"
check "import keeps provenance" "$odori" space import --db "$work/lenient-copy.sqlite" "$work/lenient.json"
check "export of the import" "$odori" space export --db "$work/lenient-copy.sqlite" -o "$work/lenient-again.json"
check "same provenance after the store" cmp "$work/lenient.json" "$work/lenient-again.json"

# Choregraphe: a behavior with a chained pose box and dance timeline (written here from the
# format), a project folder, and a routine exported as a project and learned back.
ports='<Input name="onLoad" type="1" type_size="1" nature="0" inner="1" tooltip="" id="1" /><Input name="onStart" type="1" type_size="1" nature="2" inner="0" tooltip="" id="2" /><Input name="onStop" type="1" type_size="1" nature="3" inner="0" tooltip="" id="3" /><Output name="onStopped" type="1" type_size="1" nature="1" inner="0" tooltip="" id="4" />'
timeline_box() {  # name id curves
  printf '<Box name="%s" id="%s" localization="8" tooltip="" x="0" y="0">%s<Timeline enable="1" fps="25" start_frame="1" end_frame="-1" size="80"><ActuatorList model="nao">%s</ActuatorList></Timeline></Box>\n' "$1" "$2" "$ports" "$3"
}
behavior() {  # diagram
  printf '<?xml version="1.0" encoding="UTF-8" ?>\n<ChoregrapheProject xmlns="http://www.ald.softbankrobotics.com/schema/choregraphe/project.xsd" xar_version="3">\n<Box name="root" id="-1" localization="8" tooltip="" x="0" y="0">%s<Timeline enable="0"><BehaviorLayer name="behavior_layer1"><BehaviorKeyframe name="keyframe1" index="1"><Diagram>\n%s</Diagram></BehaviorKeyframe></BehaviorLayer></Timeline></Box>\n</ChoregrapheProject>\n' "$ports" "$1"
}
head_curves='<ActuatorCurve name="value" actuator="HeadYaw" mute="0" unit="0"><Key frame="10" value="0" /><Key frame="40" value="30" /><Key frame="70" value="-20" /></ActuatorCurve><ActuatorCurve name="value" actuator="HeadPitch" mute="0" unit="0"><Key frame="25" value="41" /></ActuatorCurve><ActuatorCurve name="value" actuator="HipPitch" mute="0" unit="0"><Key frame="10" value="-2" /></ActuatorCurve><ActuatorCurve name="value" actuator="LHipPitch" mute="1" unit="0"><Key frame="30" value="-20" /></ActuatorCurve>'
pose_curves='<ActuatorCurve name="value" actuator="HeadYaw" mute="0" unit="0"><Key frame="20" value="-45" /></ActuatorCurve>'
mkdir -p "$work/party/behavior_1"
behavior "$(timeline_box 'Go to pose' 1 "$pose_curves")$(timeline_box Dance 2 "$head_curves")$(timeline_box Spare 3 "$pose_curves")<Link inputowner=\"2\" indexofinput=\"2\" outputowner=\"1\" indexofoutput=\"4\" /><Link inputowner=\"1\" indexofinput=\"2\" outputowner=\"0\" indexofoutput=\"2\" />" \
  >"$work/party/behavior_1/behavior.xar"
printf '<?xml version="1.0" encoding="UTF-8" ?>\n<Package name="Party" format_version="4"><Manifest src="manifest.xml" /><BehaviorDescriptions><BehaviorDescription name="behavior" src="behavior_1" xar="behavior.xar" /></BehaviorDescriptions></Package>\n' \
  >"$work/party/Party.pml"
cp "$db" "$work/before.sqlite"
fails "strict refuses Pepper's joints in a behavior" "(box 'Dance'), ActuatorCurve HipPitch: unknown joint 'HipPitch'" \
  "$odori" space learn --strict --db "$db" "$work/party/behavior_1/behavior.xar"
printf '<ChoregrapheProject><Box name="root">\n<Timeline enable="1">' >"$work/broken.xar"
fails "bad XML" "broken.xar:2: not well-formed XML" "$odori" space learn --db "$db" "$work/party" "$work/broken.xar"
behavior "$(timeline_box Dance 1 '<ActuatorCurve name="value" actuator="HeadYaw" mute="0" unit="0"><Key frame="30" value="1" /><Key frame="20" value="2" /></ActuatorCurve>')" >"$work/unordered.xar"
fails "keys out of order" "(box 'Dance'), Key of HeadYaw: keys out of order: frame 20 after frame 30" \
  "$odori" space learn --db "$db" "$work/unordered.xar"
behavior "" >"$work/still.xar"
fails "no motion timeline" "still.xar: the behavior has no motion timeline" "$odori" space learn --db "$db" "$work/still.xar"
check "nothing written after bad behaviors" cmp "$db" "$work/before.sqlite"
cp "$db" "$work/choregraphe.sqlite"
check "learn a Choregraphe project folder" "$odori" space learn --db "$work/choregraphe.sqlite" "$work/party"
says "timelines in play order" "learned 'Party/behavior_1/Go to pose' from"
says "the dance timeline" "learned 'Party/behavior_1/Dance' from"
says "behavior clamped" "clamped HeadPitch: 4 of 4 values clamped, by up to 11.5 deg"
says "behavior skipped" "skipped joints the robot lacks: HipPitch"
says "unlinked timeline flagged" "note: no Link from the behavior's start reaches this timeline: Choregraphe never plays it"
check "learn the behavior again" "$odori" space learn --db "$work/choregraphe.sqlite" "$work/party/behavior_1/behavior.xar"
says "same timelines, nothing added" "already in the space (same content), nothing added"

check "export a routine's keyposes for Choregraphe" "$odori" space export-routine --db "$db" tap-phrase-a --keyposes --format choregraphe -o "$work/tap-project"
says "project written" "as a Choregraphe project to"
check "project files" test -s "$work/tap-project/tap-phrase-a.pml" -a -s "$work/tap-project/manifest.xml" -a -s "$work/tap-project/behavior_1/behavior.xar"
check "project is XML Choregraphe reads" /usr/bin/python3 -c "
import sys, xml.etree.ElementTree as ET
d = sys.argv[1]
pml = ET.parse(d + '/tap-phrase-a.pml').getroot()
b = pml.find('BehaviorDescriptions/BehaviorDescription')
assert (b.get('src'), b.get('xar')) == ('behavior_1', 'behavior.xar')
ns = {'c': 'http://www.aldebaran-robotics.com/schema/choregraphe/project.xsd'}
xar = ET.parse(d + '/behavior_1/behavior.xar').getroot()
curves = xar.findall('.//c:ActuatorCurve', ns)
assert len(curves) == 26 and {c.get('unit') for c in curves if c.get('actuator').endswith('Hand')} == {'1'}
assert [k.get('frame') for k in curves[0].findall('c:Key', ns)] == ['25', '38', '50', '63']
" "$work/tap-project"
check "the exported project learns back" "$odori" space learn --db "$work/choregraphe.sqlite" "$work/tap-project"
says "learned back" "learned 'tap-phrase-a/behavior_1/tap-phrase-a' from"
says "same elements as the routine's" "L1 +0 L2 +0 L3 +0 elements, 4 postures, 1 routine"

check "export what play dances as motion" "$odori" space export-routine --db "$db" tap-phrase-a --format motion -o "$work/r.motion"
says "sampled trajectory written" "wrote routine 'tap-phrase-a' (39 frames at 25 Hz) as Webots .motion"
says "margins found in Bullet" "Bullet playback: stayed up; min COM margin"
check "motion header" grep -q '^#WEBOTS_MOTION,V1.0,HeadYaw' "$work/r.motion"
check "one row per frame" test "$(grep -c '^[0-9]' "$work/r.motion")" -eq 39
check "export keyposes as motion" "$odori" space export-routine --db "$db" tap-phrase-a --keyposes --format motion -o "$work/k.motion"
says "keyposes written" "wrote routine 'tap-phrase-a' (4 keyposes) as Webots .motion"
check "one row per keypose" test "$(grep -c '^[0-9]' "$work/k.motion")" -eq 4
check "export what play dances on a tempo for NAOqi" "$odori" space export-routine --db "$db" tap-phrase-a --format naoqi --bpm 100 --rate 50 --fail-on-fall -o "$work/play.py"
says "retimed and sampled" "on 100 BPM, sampled at 50 Hz"
check "naoqi script compiles" /usr/bin/python3 -m py_compile "$work/play.py"
check "naoqi script says what Bullet found" grep -q 'Bullet playback: stayed up' "$work/play.py"
check "export what play dances for Choregraphe" "$odori" space export-routine --db "$db" tap-phrase-a --format choregraphe -o "$work/played-project"
check "project notes what Bullet found" grep -q '^<!-- Bullet playback: stayed up' "$work/played-project/behavior_1/behavior.xar"
fails "Choregraphe holds 25 keys a second" "at most 25 keys a second" "$odori" space export-routine --db "$db" tap-phrase-a --format choregraphe --rate 50 -o "$work/x-project"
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
fails "routine to png" "renders to .mp4, .webm or .webp" "$odori" render routine --db "$db" tap-phrase-a -o "$work/tap.png"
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
# A 10 fps video thins only its frames: balance is sampled every 10 ms with or without it.
check "play json with a video" "$odori" play --db "$db" tap_phrase_b --json --report "$work/video.json" --video "$work/sim10.mp4" --size 320x256 --fps 10 --tail 0
check "play json without a video" "$odori" play --db "$db" tap_phrase_b --json --report "$work/novideo.json" --tail 0
check "same margins with and without a video" /usr/bin/python3 -c '
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for key in ("min_com_margin_m", "min_com_margin_time_s", "min_zmp_margin_m", "min_zmp_margin_time_s"):
    assert a["result"][key] == b["result"][key], (key, a["result"][key], b["result"][key])
' "$work/video.json" "$work/novideo.json"
printf '0.0 0.6\n1.2, 1.8 # the last beats\n2.4\n' >"$work/beats.txt"
check "play on beats" "$odori" play --db "$db" tap_phrase_b --beats "$work/beats.txt" --beats-per-step 2 --tail 0
printf '0.0 0.6\n1.2 one\n' >"$work/badbeats.txt"
fails "bad beats" "badbeats.txt:2: 'one' is not a time" "$odori" play --db "$db" tap_phrase_b --beats "$work/badbeats.txt"
fails "too few beats, named by their file" "beats file $work/beats.txt: 3 keyposes every 4 beat(s) from beat 0 need 9 beats, there are 5" "$odori" play --db "$db" tap_phrase_b --beats "$work/beats.txt" --beats-per-step 4
fails "unknown routine to play" "no routine 'nope'" "$odori" play --db "$db" nope
fails "plot not png" "the plot is a .png" "$odori" play --db "$db" tap_phrase_b --plot "$work/m.jpg"
fails "video not mp4" "renders to .mp4, .webm or .webp" "$odori" play --db "$db" tap_phrase_b --video "$work/v.avi"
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
# A space made for a mesh robot: the space keeps the URDF's text, so every command that draws
# it says again where its meshes are; those that do not draw it say nothing of them.
cat >"$work/bot/meshbot-space.json" <<'JSON'
{"format": "odori-space-config", "version": 1, "name": "meshbot",
 "robot": {"urdf": "meshbot.urdf"},
 "limbs": [{"name": "N", "joints": ["neck"], "constraint": 0, "neighborhood": 1}]}
JSON
cat >"$work/bot/turns.json" <<'JSON'
{"format": "odori-demonstration", "version": 1, "name": "turns", "units": "deg",
 "joints": ["neck"], "poses": [{"time": 0, "values": [0]}, {"time": 1, "values": [40]}]}
JSON
mdb=$work/meshbot.sqlite
check "mesh space init with --mesh-path" env -u ROS_PACKAGE_PATH "$odori" space init --db "$mdb" --config "$work/bot/meshbot-space.json" --mesh-path "$work/pkgs"
cp "$work/err" "$work/m.err"; check "init: every mesh found" test ! -s "$work/m.err"
check "mesh space learns" env -u ROS_PACKAGE_PATH "$odori" space learn --db "$mdb" "$work/bot/turns.json"
cp "$work/err" "$work/m.err"; check "learning does not draw: no mesh note" test ! -s "$work/m.err"
mposture=$(sqlite3 "$mdb" "SELECT max(id) FROM posture")
check "mesh posture without --mesh-path" env -u ROS_PACKAGE_PATH "$odori" render posture --db "$mdb" "$mposture" -o "$work/mp.png"
cp "$work/err" "$work/m.err"
check "stored robot: one summary line" test "$(grep -c 'warning' "$work/m.err")" -eq 1
check "stored robot: both missing" grep -qF "2 of 2 mesh files not found" "$work/m.err"
check "stored robot: the note" grep -qF "give --mesh-path DIR with DIR holding bot_meshes/" "$work/m.err"
check "mesh posture with --mesh-path" env -u ROS_PACKAGE_PATH "$odori" render posture --db "$mdb" "$mposture" -o "$work/mp2.png" --mesh-path "$work/pkgs" --mesh-path "$work/bot"
cp "$work/err" "$work/m.err"; check "stored robot, meshes found: no warning" test ! -s "$work/m.err"
check "the meshes change the picture" bash -c "! cmp -s '$work/mp.png' '$work/mp2.png'"

printf 'garbage that is not sqlite, long enough to hold a header page...' >"$work/junk.sqlite"
fails "corrupt database" "left untouched" "$odori" space show --db "$work/junk.sqlite"

check "robot info" "$odori" robot info "$data/robots/nao/nao.urdf" --coupling-limits "$data/robots/nao/coupling_limits.json"
says "robot mass" "mass 5.30535 kg"
fails "malformed urdf" "malformed URDF" "$odori" robot info "$bad"

summary
