"""Writes a database of journaled sessions with a given `odori` build, for later builds to replay:
plain posture sessions (hidden items, a practice round, a pause), semi-interactive ones (breeding
ahead, and choosing from one pool), routine sessions (danced in physics first, and not), and one
closed part-way through a generation with an invitation revoked; simulated evaluators score
them to the end. Usage: record_journals.py <odori> <database to write>"""
import json
import os
import signal
import sqlite3
import subprocess
import sys

ODORI, DB = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
TOKEN = "recorded-journals-operator-token-0123456789"
for suffix in ("", "-wal", "-shm"):
    if os.path.exists(DB + suffix):
        os.remove(DB + suffix)
subprocess.run([ODORI, "space", "demo", "--db", DB], check=True, capture_output=True)
env = dict(os.environ, ODORI_OPERATOR_TOKEN=TOKEN)
server = subprocess.Popen([ODORI, "serve", "--db", DB, "--port", "0", "--render-workers", "0"],
                          stdout=subprocess.PIPE, text=True, env=env)
for line in server.stdout:
    if line.startswith("odori: serving on http://"):
        env["ODORI_URL"] = "ws://" + line.split("http://")[1].split()[0] + "/ws"
    if line.startswith("health:"):
        break


def odori(*args, token=None):
    r = subprocess.run([ODORI, *args], capture_output=True, text=True, timeout=1800,
                       env=dict(env, ODORI_TOKEN=token) if token else env)
    if r.returncode != 0:
        raise SystemExit(f"{args}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r.stdout


def call(kind, fields=None, token=None):
    return json.loads(odori("client", "call", kind, json.dumps(fields or {}), token=token))["result"]


space = call("space.list")["spaces"][0]
free = [limb["limb"] for limb in space["limbs"] if limb["free"]]


def session(start=True, **fields):
    sid = call("session.create", {"space": space["space"], **fields})["session"]
    if start:
        call("session.control", {"session": sid, "action": "start"})
    return sid


def bots(sid, count, seed, *extra):
    odori("bots", "--session", sid, "--count", str(count), "--seed", str(seed), *extra)


# s1: every hidden item and a practice round, paused and resumed before anyone scores.
s = session(limbs=free, population=8, generations=4, seed=11, reference=True, repeats=2,
            practice=2)
call("session.control", {"session": s, "action": "pause"})
call("session.control", {"session": s, "action": "resume"})
bots(s, 4, 1)
# s2: no balance screen; the bots judge by looks.
bots(session(limbs=free[:2], population=6, generations=3, seed=2, balance_check=False), 3, 2,
     "--db", DB)
# s3, s4: semi-interactive, breeding ahead (the default) and choosing from one pool; a panel
# the machine can learn, so that it scores some candidates alone.
bots(session(limbs=free, population=10, generations=8, seed=3, machine={"threshold": 0.3}), 4, 3,
     "--agreement", "1", "--noise", "0.02", "--db", DB)
bots(session(limbs=free, population=8, generations=6, seed=4, reference=True,
             machine={"ahead": 0, "threshold": 0.3}), 3, 4,
     "--agreement", "1", "--noise", "0.02", "--db", DB)
# s5, s6: routines of the postures s1-s4 left scored, danced in physics first, and not.
bots(session(population=4, generations=3, seed=5,
             routines={"length": 4, "warmup": 20, "step": 0.8}), 3, 5)
bots(session(population=3, generations=2, seed=6,
             routines={"length": 3, "warmup": 10, "step": 0.6, "check": False}), 2, 6)
# s7: two of the first generation's candidates scored, one invitation revoked, then closed.
s = session(limbs=free, population=5, generations=3, seed=7)
judge = call("invite.create", {"session": s, "name": "left early"})
gone = call("invite.create", {"session": s, "name": "revoked"})
order = call("session.get", {"session": s}, token=judge["token"])["candidates"]
for k, c in enumerate(order[:2]):
    call("score.submit", {"session": s, "candidate": c["candidate"], "score_id": f"left-{k}",
                          "scores": {"basic feature retention": 3 + k, "innovation": 8 - k}},
         token=judge["token"])
call("invite.revoke", {"session": s, "invite": gone["invite"]})
call("session.control", {"session": s, "action": "pause"})
call("session.control", {"session": s, "action": "close"})

server.send_signal(signal.SIGTERM)
if server.wait(timeout=120) != 0:
    raise SystemExit("the server did not stop cleanly")
# Compacted; closing the last connection folds the WAL back into the file.
db = sqlite3.connect(DB)
db.execute("VACUUM")
db.close()
