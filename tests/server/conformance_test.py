"""Protocol conformance of a real odori server on loopback, spoken to as an independent client:
Debian's python3-websockets and python3-jsonschema, nothing shared with the server's code.

Usage: conformance_test.py <odori binary> <source dir>

Every frame the server sends is validated against protocol/schema/<type>.json. Covers every
message type and error code, request/reply pairing, roles, images, resume after reconnect,
malformed input, limits (oversize and binary frames, floods, idle and unread connections), a
whole session with scripted evaluators, replay, and a SIGKILL in the middle of a generation."""
import asyncio
import base64
import csv
import io
import json
import re
import os
import pathlib
import signal
import socket
import sqlite3
import struct
import subprocess
import sys
import tempfile
import unittest
import urllib.error
import urllib.request

import jsonschema
import websockets

ODORI = os.path.abspath(sys.argv[1])
SOURCE = pathlib.Path(sys.argv[2])
OPERATOR = "conformance-operator-token-0123456789"
PAPER = ["basic feature retention", "innovation"]

STORE, SCHEMAS = {}, {}
for path in sorted((SOURCE / "protocol" / "schema").glob("*.json")):
    schema = json.loads(path.read_text())
    STORE[schema["$id"]] = schema
    SCHEMAS[path.stem] = schema


def check_schema(message):
    schema = SCHEMAS[message["type"]]
    resolver = jsonschema.RefResolver(base_uri=schema["$id"], referrer=schema, store=STORE)
    jsonschema.Draft202012Validator(schema, resolver=resolver).validate(message)


class Server:
    """One `odori serve` process on a free port, on a database holding the demo space."""

    def __init__(self, db, *extra):
        self.db, self.extra = db, list(extra)
        self.proc = None
        self.port = None

    def start(self):
        env = dict(os.environ, ODORI_OPERATOR_TOKEN=OPERATOR)
        self.proc = subprocess.Popen(
            [ODORI, "serve", "--db", self.db, "--port", "0", *self.extra],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        self.lines = []
        for line in self.proc.stdout:
            self.lines.append(line)
            if line.startswith("odori: serving on http://127.0.0.1:"):
                self.port = int(line.split("127.0.0.1:")[1].split()[0])
            if line.startswith("health:"):
                break
        if self.port is None:
            raise RuntimeError("server did not start:\n" + "".join(self.lines) + self.proc.stdout.read())
        return self

    @property
    def ws(self):
        return f"ws://127.0.0.1:{self.port}/ws"

    def http(self, path, token=None):
        request = urllib.request.Request(f"http://127.0.0.1:{self.port}{path}")
        if token:
            request.add_header("Authorization", "Bearer " + token)
        try:
            with urllib.request.urlopen(request, timeout=60) as r:
                return r.status, r.headers.get("Content-Type"), r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.headers.get("Content-Type"), e.read()

    def terminate(self):
        self.proc.send_signal(signal.SIGTERM)
        out, _ = self.proc.communicate(timeout=60)
        return self.proc.returncode, out

    def kill(self):
        self.proc.kill()
        self.proc.communicate(timeout=60)


class Client:
    """A protocol client: requests get the reply with their id; events are kept in order."""

    def __init__(self, ws):
        self.ws, self.events, self.replies, self.counter = ws, [], {}, 0

    @classmethod
    async def open(cls, url, token=None, expect_role=None):
        c = cls(await websockets.connect(url, max_size=1 << 24, ping_interval=None))
        if token is not None:
            welcome = await c.request({"type": "hello", "protocol": 1, "token": token})
            assert welcome["type"] == "welcome", welcome
            if expect_role:
                assert welcome["role"] == expect_role, welcome
            c.welcome = welcome
        return c

    async def frame(self):
        message = json.loads(await asyncio.wait_for(self.ws.recv(), 60))
        check_schema(message)
        return message

    async def pump(self):
        message = await self.frame()
        if message["type"] == "event":
            self.events.append(message)
        else:
            self.replies[message.get("id")] = message
        return message

    async def request(self, message, raw=None):
        self.counter += 1
        rid = message.get("id") or f"r{self.counter}"
        message = dict(message, id=rid)
        await self.ws.send(raw if raw is not None else json.dumps(message))
        while rid not in self.replies:
            await self.pump()
        return self.replies.pop(rid)

    async def result(self, message):
        reply = await self.request(message)
        assert reply["type"] in ("result", "welcome"), reply
        return reply.get("result", reply)

    async def event(self, name, session=None, **match):
        while True:
            for i, e in enumerate(self.events):
                if e["name"] == name and session in (None, e["session"]) and \
                        all(e["data"].get(k) == v for k, v in match.items()):
                    return self.events.pop(i)
            await self.pump()

    async def close(self):
        await self.ws.close()


def run(coroutine):
    return asyncio.run(coroutine)


class Conformance(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.db = os.path.join(cls.tmp.name, "odori.sqlite")
        subprocess.run([ODORI, "space", "demo", "--db", cls.db], check=True, capture_output=True)
        with sqlite3.connect(cls.db) as c:
            cls.space = c.execute("SELECT name FROM space").fetchone()[0]
            cls.limbs = [r[0] for r in c.execute(
                "SELECT name FROM limb WHERE constrained = 0 ORDER BY idx")]
        cls.server = Server(cls.db, "--render-workers", "1", "--image-size", "256x256",
                            "--max-rate", "200").start()

    @classmethod
    def tearDownClass(cls):
        code, out = cls.server.terminate()
        assert code == 0, out
        cls.tmp.cleanup()

    async def operator(self):
        return await Client.open(self.server.ws, OPERATOR, "operator")

    async def new_session(self, op, population=4, generations=2, **extra):
        created = await op.result({"type": "session.create", "space": self.space,
                                   "limbs": self.limbs[:2], "population": population,
                                   "generations": generations, "seed": 7, **extra})
        return created["session"]

    async def invite(self, op, session, name="judge"):
        return await op.result({"type": "invite.create", "session": session, "name": name})

    async def running_with_judge(self, op):
        """A new session, started, with one evaluator connected: (session, invitation, client)."""
        sid = await self.new_session(op)
        await op.result({"type": "session.control", "session": sid, "action": "start"})
        judge = await self.invite(op, sid)
        return sid, judge, await Client.open(self.server.ws, judge["token"], "evaluator")

    # --- handshake ------------------------------------------------------------------------------

    def test_hello_welcome_names_role_and_limits(self):
        async def body():
            c = await self.operator()
            self.assertEqual(c.welcome["protocol"], 1)
            self.assertIn("max_frame_bytes", c.welcome["limits"])
            self.assertTrue(c.welcome["server"].startswith("odori"))
            await c.close()
        run(body())

    def test_unsupported_version_gets_typed_error_and_clean_close(self):
        async def body():
            c = await Client.open(self.server.ws)
            reply = await c.request({"type": "hello", "protocol": 2, "token": OPERATOR})
            self.assertEqual(reply["code"], "version_unsupported")
            with self.assertRaises(websockets.exceptions.ConnectionClosed):
                await c.frame()
            self.assertEqual(c.ws.close_code, 1002)
        run(body())

    def test_unknown_token_is_unauthorized_and_closed(self):
        async def body():
            c = await Client.open(self.server.ws)
            reply = await c.request({"type": "hello", "protocol": 1, "token": "not-a-token-at-all"})
            self.assertEqual((reply["code"], reply["field"]), ("unauthorized", "token"))
            with self.assertRaises(websockets.exceptions.ConnectionClosed):
                await c.frame()
            self.assertEqual(c.ws.close_code, 1008)
        run(body())

    def test_request_before_hello_is_unauthorized(self):
        async def body():
            c = await Client.open(self.server.ws)
            reply = await c.request({"type": "session.list"})
            self.assertEqual(reply["code"], "unauthorized")
            self.assertEqual((await c.result({"type": "hello", "protocol": 1, "token": OPERATOR}))["role"], "operator")
            self.assertEqual((await c.request({"type": "hello", "protocol": 1, "token": OPERATOR}))["code"], "conflict")
            await c.close()
        run(body())

    # --- operator requests ----------------------------------------------------------------------

    def test_what_the_dashboard_reads(self):
        async def body():
            op = await self.operator()
            spaces = (await op.result({"type": "space.list"}))["spaces"]
            space = next(s for s in spaces if s["space"] == self.space)
            self.assertEqual([l["limb"] for l in space["limbs"] if l["free"]], self.limbs)
            self.assertTrue(space["learned_postures"])
            sid = await self.new_session(op, practice=2)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            judges = [await self.invite(op, sid, f"judge {i}") for i in range(2)]
            clients = [await Client.open(self.server.ws, j["token"], "evaluator") for j in judges]
            mine = await clients[0].result({"type": "session.get", "session": sid})
            self.assertEqual(len(mine["practice"]), 2)
            self.assertEqual(mine["views"][0], "three-quarter")
            status, kind, png = self.server.http(mine["practice"][0]["image"], judges[0]["token"])
            self.assertEqual((status, kind, png[:4]), (200, "image/png", b"\x89PNG"))
            image = mine["candidates"][0]["image"]
            self.assertEqual(self.server.http(image + "?view=side", judges[0]["token"])[0], 200)
            status, _, body_text = self.server.http(image + "?view=under", judges[0]["token"])
            self.assertEqual(status, 400)
            self.assertIn(b"view", body_text)
            # Both judges give every candidate the same scores: perfect interval agreement.
            for judge, c in zip(judges, clients):
                got = await c.result({"type": "session.get", "session": sid})
                for k, cand in enumerate(got["candidates"]):
                    value = 1 + int(cand["candidate"][-1]) * 2
                    await c.result({"type": "score.submit", "session": sid, "candidate": cand["candidate"],
                                    "score_id": f"{judge['invite']}-{k}",
                                    "scores": {PAPER[0]: value, PAPER[1]: 11 - value}})
            seen = await op.result({"type": "session.get", "session": sid})
            self.assertEqual(sorted(e["name"] for e in seen["evaluators"]), ["judge 0", "judge 1"])
            self.assertTrue(all(e["scores"] == 4 for e in seen["evaluators"]), seen["evaluators"])
            self.assertEqual(seen["agreement"][0]["alpha"][PAPER[0]], 1.0)
            for statistics in (seen["agreement"][0]["statistics"][PAPER[0]], seen["panel_agreement"][PAPER[0]]):
                self.assertEqual(statistics["alpha_ordinal"], 1.0)
                self.assertAlmostEqual(statistics["icc_average"], 1.0)
                self.assertEqual(statistics["icc_candidates"], 4)
            status, kind, csv_text = self.server.http(f"/sessions/{sid}/scores.csv", OPERATOR)
            self.assertEqual((status, kind), (200, "text/csv; charset=utf-8"))
            self.assertEqual(len(csv_text.decode().strip().splitlines()), 1 + 8)
            status, _, report = self.server.http(f"/sessions/{sid}/report.json", OPERATOR)
            self.assertEqual((status, json.loads(report)["generations"][0]["generation"]), (200, 0))
            self.assertEqual(self.server.http(f"/sessions/{sid}/scores.csv", judges[0]["token"])[0], 403)
            self.assertEqual(self.server.http(f"/sessions/{sid}/secrets.txt", OPERATOR)[0], 404)
            routine = space["routines"][0]["routine"]
            status, kind, video = self.server.http(f"/routines/{self.space}/{routine}.webp", OPERATOR)
            self.assertEqual((status, kind, video[:4], video[8:12]), (200, "image/webp", b"RIFF", b"WEBP"))
            status, _, report = self.server.http(f"/routines/{self.space}/{routine}.json", OPERATOR)
            self.assertEqual(status, 200)
            self.assertIn("fell", json.loads(report)["result"])
            self.assertEqual(self.server.http(f"/routines/{self.space}/{routine}.json", judges[0]["token"])[0], 403)
            self.assertEqual(self.server.http(f"/routines/{self.space}/no-such.json", OPERATOR)[0], 404)
            self.assertEqual(self.server.http(f"/routines/{self.space}/{routine}.gif", OPERATOR)[0], 404)
            forbidden = await clients[0].request({"type": "space.list"})
            self.assertEqual(forbidden["code"], "forbidden")
            for c in clients + [op]:
                await c.close()
        run(body())

    def test_a_routine_session_shows_each_candidate_as_a_video(self):
        async def body():
            op = await self.operator()
            # A finished posture session leaves scored postures to compose routines from.
            posture_sid = await self.new_session(op, population=3, generations=1)
            await op.result({"type": "session.control", "session": posture_sid, "action": "start"})
            judge = await self.invite(op, posture_sid)
            scorer = await Client.open(self.server.ws, judge["token"], "evaluator")
            await scorer.result({"type": "events.resume", "session": posture_sid, "after_seq": 0})
            await score_all(scorer, posture_sid, 0, lambda c: (6, 4))
            sid = (await op.result({"type": "session.create", "space": self.space,
                                    "population": 2, "generations": 1, "seed": 3,
                                    "routines": {"length": 3, "step": 0.6, "warmup": 10}}))["session"]
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            # Nobody sees a routine before the server has danced it in physics.
            checking = await op.event("routines.checking", session=sid)
            self.assertEqual(len(checking["data"]["candidates"]), 2)
            # Each check is journaled as it comes; every place ends standing or left out.
            stood, fell = set(), []
            while len(stood) + sum(f["replaced_by"] is None for f in fell) < 2:
                checked = await op.event("routines.checked", session=sid)
                self.assertEqual(len(checked["data"]["stood"]) + len(checked["data"]["fell"]), 1)
                stood |= set(checked["data"]["stood"])
                fell += checked["data"]["fell"]
            # The first routine that stood opens the generation, the others join it.
            started = await op.event("generation.started", session=sid)
            self.assertEqual(len(started["data"]["candidates"]), 1)
            self.assertLessEqual(started["data"]["checking"], 1)
            shown = {c["candidate"] for c in started["data"]["candidates"]}
            for _ in range(len(stood) - 1):
                grown = await op.event("generation.grown", session=sid)
                self.assertEqual(grown["data"]["checking"], 0)
                shown |= {c["candidate"] for c in grown["data"]["candidates"]}
            self.assertEqual(shown, stood)
            self.assertTrue(shown.isdisjoint(f["candidate"] for f in fell))
            dancer = await self.invite(op, sid)
            c = await Client.open(self.server.ws, dancer["token"], "evaluator")
            await c.result({"type": "events.resume", "session": sid, "after_seq": 0})
            mine = await c.result({"type": "session.get", "session": sid})
            self.assertEqual(mine["views"], ["motion"])
            image = mine["candidates"][0]["image"]
            self.assertTrue(image.endswith(".webp"), image)
            status, kind, video = self.server.http(image, dancer["token"])
            self.assertEqual((status, kind, video[:4], video[8:12]), (200, "image/webp", b"RIFF", b"WEBP"))
            # A routine is a video, a posture a picture; and only its own session's people see it.
            self.assertEqual(self.server.http(image[:-5] + ".png", dancer["token"])[0], 404)
            # The operator can read how the robot danced it: the playback report.
            status, kind, report = self.server.http(image[:-5] + ".json", OPERATOR)
            self.assertEqual((status, kind), (200, "application/json"))
            self.assertIn("fell", json.loads(report)["result"])
            self.assertEqual(self.server.http(image[:-5] + ".json", dancer["token"])[0], 403)
            self.assertEqual(self.server.http(image, judge["token"])[0], 403)
            status, _, text = self.server.http(f"/renders/{posture_sid}.g0c0.webp", judge["token"])
            self.assertEqual(status, 404)
            self.assertIn(b"postures", text)
            await score_all(c, sid, 0, lambda cand: (8, 7))
            await op.event("session.finished")
            spaces = (await op.result({"type": "space.list"}))["spaces"]
            space = next(s for s in spaces if s["space"] == self.space)
            self.assertTrue(any(r["routine"].startswith(sid + " ") and r["steps"] == 3
                                for r in space["routines"]), space["routines"])
            for client in (scorer, c, op):
                await client.close()
            return sid
        sid = run(body())
        # What physics showed is journaled: replay needs no physics to agree with it.
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)


    def test_session_lifecycle_and_errors(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op)
            got = await op.result({"type": "session.get", "session": sid})
            self.assertEqual((got["phase"], got["criteria"][0]["name"]), ("created", PAPER[0]))
            listed = await op.result({"type": "session.list"})
            self.assertIn(sid, [s["session"] for s in listed["sessions"]])
            started = await op.result({"type": "session.control", "session": sid, "action": "start"})
            self.assertEqual(started["phase"], "running")
            e = await op.event("generation.started", generation=0)
            self.assertEqual(len(e["data"]["candidates"]), 4)
            self.assertTrue(all(c["image"].startswith("/renders/") for c in e["data"]["candidates"]))
            again = await op.request({"type": "session.control", "session": sid, "action": "start"})
            self.assertEqual(again["code"], "conflict")
            for action, phase in (("pause", "paused"), ("resume", "running"), ("close", "closed")):
                self.assertEqual((await op.result({"type": "session.control", "session": sid,
                                                   "action": action}))["phase"], phase)
            missing = await op.request({"type": "session.get", "session": "s999999"})
            self.assertEqual((missing["code"], missing["field"]), ("not_found", "session"))
            bad_limb = await op.request({"type": "session.create", "space": self.space,
                                         "limbs": ["tail"], "population": 4, "generations": 1, "seed": 1})
            self.assertEqual((bad_limb["code"], bad_limb["field"]), ("bad_request", "limbs[0]"))
            self.assertIn("tail", bad_limb["message"])
            no_space = await op.request({"type": "session.create", "space": "nowhere",
                                         "limbs": ["x"], "population": 4, "generations": 1, "seed": 1})
            self.assertEqual((no_space["code"], no_space["field"]), ("not_found", "space"))
            await op.close()
        run(body())

    def test_replies_pair_with_requests_when_pipelined(self):
        async def body():
            op = await self.operator()
            ids = [f"p{i}" for i in range(20)]
            for rid in ids:
                await op.ws.send(json.dumps({"type": "session.list", "id": rid}))
            seen = []
            while len(seen) < len(ids):
                m = await op.pump()
                if m["type"] != "event":
                    seen.append(m["id"])
            self.assertEqual(sorted(seen), sorted(ids))
            await op.close()
        run(body())

    # --- evaluators and roles -------------------------------------------------------------------

    def test_pictures_come_at_the_size_asked_within_limits(self):
        def png_size(png):
            self.assertTrue(png.startswith(b"\x89PNG"))
            return int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")

        def hits():
            _, _, text = self.server.http("/metrics")
            line = next(l for l in text.decode().splitlines() if l.startswith("odori_render_cache_hits_total"))
            return float(line.split()[-1])

        async def body():
            op = await self.operator()
            sid, judge, ev = await self.running_with_judge(op)
            got = await ev.result({"type": "session.get", "session": sid})
            image = got["candidates"][0]["image"]
            token = judge["token"]
            # The server's own size, then the sizes asked for; one side alone keeps the shape.
            self.assertEqual(png_size(self.server.http(image, token)[2]), (256, 256))
            status, _, png = self.server.http(image + "?w=320&h=480", token)
            self.assertEqual((status, png_size(png)), (200, (320, 480)))
            self.assertEqual(png_size(self.server.http(image + "?w=640", token)[2]), (640, 640))
            self.assertEqual(png_size(self.server.http(image + "?h=1600&view=front", token)[2]), (1600, 1600))
            # A size asked for again comes from the cache.
            before = hits()
            self.assertEqual(self.server.http(image + "?w=320&h=480", token)[2], png)
            self.assertEqual(hits(), before + 1)
            # Outside the limits, or not a whole number: 400, naming the field and the limits.
            for query, field in (("w=127", b"w"), ("h=1601", b"h"), ("w=abc", b"w"), ("w=320&h=-5", b"h"),
                                 ("w=3.5", b"w"), ("w=", None)):
                status, kind, text = self.server.http(f"{image}?{query}", token)
                if field is None:
                    self.assertEqual(status, 200, query)
                    continue
                self.assertEqual((status, kind), (400, "text/plain; charset=utf-8"), query)
                self.assertTrue(text.startswith(field + b":"), text)
                self.assertIn(b"128 to 1600", text)
            # The base posture framed as a candidate is, at its size; an unknown candidate is 404.
            first = got["candidates"][0]["candidate"]
            status, _, png = self.server.http(f"{got['base_image']}?frame={first}&w=200&h=200", token)
            self.assertEqual((status, png_size(png)), (200, (200, 200)))
            self.assertEqual(self.server.http(f"{got['base_image']}?frame=g9c9", token)[0], 404)
            # An imagined candidate names the learned posture it came from; a learned one has none.
            for c in got["candidates"]:
                parent = f"/renders/{sid}.parent-{c['candidate']}.png"
                if "parent_image" in c:
                    self.assertEqual(c["parent_image"], parent)
                    status, _, png = self.server.http(parent + "?w=256", token)
                    self.assertEqual((status, png_size(png)), (200, (256, 256)))
                else:
                    self.assertEqual(self.server.http(parent, token)[0], 404)
            self.assertTrue(any("parent_image" in c for c in got["candidates"]),
                            "the demo's first generation has imagined candidates")
            self.assertEqual(self.server.http(f"/renders/{sid}.parent-g9c9.png", token)[0], 404)
            await ev.close()
            await op.close()
        run(body())

    def test_evaluator_roles_images_and_scores(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op)
            other = await self.new_session(op)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            await op.result({"type": "session.control", "session": other, "action": "start"})
            invitation = await self.invite(op, sid)
            self.assertGreaterEqual(len(invitation["token"]), 22)
            self.assertIn("token=" + invitation["token"], invitation["url"])
            ev = await Client.open(self.server.ws, invitation["token"], "evaluator")
            self.assertEqual(ev.welcome["session"], sid)
            resumed = await ev.result({"type": "events.resume", "session": sid, "after_seq": 0})
            self.assertFalse(resumed["more"])
            assigned = await ev.event("candidates.assigned")
            order = assigned["data"]["order"]
            self.assertEqual(len(order), 4)
            # Operator requests are forbidden to evaluators.
            for m in ({"type": "session.list"},
                      {"type": "session.control", "session": sid, "action": "pause"},
                      {"type": "invite.create", "session": sid, "name": "x"},
                      {"type": "invite.revoke", "session": sid, "invite": "e0"},
                      {"type": "session.create", "space": self.space, "limbs": self.limbs[:1],
                       "population": 2, "generations": 1, "seed": 1}):
                self.assertEqual((await ev.request(m))["code"], "forbidden", m["type"])
            # Another session: not readable, not scorable, its images not served.
            self.assertEqual((await ev.request({"type": "session.get", "session": other}))["code"], "forbidden")
            self.assertEqual((await ev.request({"type": "events.resume", "session": other, "after_seq": 0}))["code"], "forbidden")
            score = {"type": "score.submit", "session": other, "candidate": "g0c0", "score_id": "x1",
                     "scores": {PAPER[0]: 5, PAPER[1]: 5}}
            self.assertEqual((await ev.request(score))["code"], "forbidden")
            status, _, _ = self.server.http(f"/renders/{other}.g0c0.png", invitation["token"])
            self.assertEqual(status, 403)
            status, ctype, png = self.server.http(assigned["data"]["images"][0], invitation["token"])
            self.assertEqual((status, ctype), (200, "image/png"))
            self.assertTrue(png.startswith(b"\x89PNG"))
            self.assertEqual(self.server.http(assigned["data"]["images"][0])[0], 401)
            status, _, png2 = self.server.http(assigned["data"]["images"][0] + "?token=" + invitation["token"])
            self.assertEqual((status, png2), (200, png))
            self.assertEqual(self.server.http(f"/renders/{sid}.g9c9.png", invitation["token"])[0], 404)
            # Scores: range, criteria, unknown candidate, idempotence, conflicts.
            def submit(candidate, sid_=sid, score_id="k1", **scores):
                return {"type": "score.submit", "session": sid_, "candidate": candidate,
                        "score_id": score_id, "scores": scores or {PAPER[0]: 7, PAPER[1]: 4}}
            out_of_range = await ev.request(submit(order[0], scores=None) | {"scores": {PAPER[0]: 11, PAPER[1]: 4}})
            self.assertEqual((out_of_range["code"], out_of_range["field"]), ("bad_request", "scores." + PAPER[0]))
            missing = await ev.request(submit(order[0]) | {"scores": {PAPER[0]: 3}})
            self.assertEqual((missing["code"], missing["field"]), ("bad_request", "scores." + PAPER[1]))
            unknown = await ev.request(submit(order[0]) | {"scores": {PAPER[0]: 3, PAPER[1]: 3, "grace": 3}})
            self.assertEqual(unknown["code"], "bad_request")
            self.assertEqual((await ev.request(submit("g7c1")))["code"], "not_found")
            first = await ev.request(submit(order[0]))
            self.assertEqual(first["type"], "result")
            accepted = await ev.event("score.accepted", candidate=order[0])
            self.assertEqual((accepted["data"]["done"], accepted["data"]["of"]), (1, 4))
            self.assertEqual((await ev.request(submit(order[0])))["result"], first["result"])
            self.assertEqual((await ev.request(submit(order[1])))["code"], "conflict")  # score_id reused
            self.assertEqual((await ev.request(submit(order[0], score_id="k2")))["code"], "conflict")  # scored
            self.assertEqual((await ev.request({"type": "score.submit", "session": sid, "candidate": order[1],
                                                "score_id": "k3", "scores": {PAPER[0]: 1, PAPER[1]: 10},
                                                "comment": "arms too stiff, \"too\" symmetric"}))["type"], "result")
            mine = await ev.result({"type": "session.get", "session": sid})
            self.assertEqual(sum(c["scored"] for c in mine["candidates"]), 2)
            # Operators cannot score.
            self.assertEqual((await op.request(submit(order[2], score_id="op")))["code"], "forbidden")
            # Paused sessions take no scores.
            await op.result({"type": "session.control", "session": sid, "action": "pause"})
            self.assertEqual((await ev.request(submit(order[2], score_id="k4")))["code"], "conflict")
            # Revocation ends the evaluator's connection and its token.
            listed = await op.result({"type": "session.get", "session": sid})
            evaluator_id = listed["panel"][0]
            await op.result({"type": "invite.revoke", "session": sid, "invite": evaluator_id})
            self.assertEqual((await op.request({"type": "invite.revoke", "session": sid,
                                                "invite": evaluator_id}))["code"], "not_found")
            with self.assertRaises(websockets.exceptions.ConnectionClosed):
                while True:
                    await ev.pump()
            again = await Client.open(self.server.ws)
            self.assertEqual((await again.request({"type": "hello", "protocol": 1,
                                                   "token": invitation["token"]}))["code"], "unauthorized")
            self.assertEqual(self.server.http(assigned["data"]["images"][0], invitation["token"])[0], 401)
            await op.close()
        run(body())

    def test_resume_after_reconnect_delivers_missed_events_once(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op, population=3, generations=2)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            a_token = (await self.invite(op, sid, "a"))["token"]
            b_token = (await self.invite(op, sid, "b"))["token"]
            a = await Client.open(self.server.ws, a_token, "evaluator")
            await a.result({"type": "events.resume", "session": sid, "after_seq": 0})
            b = await Client.open(self.server.ws, b_token, "evaluator")
            await b.result({"type": "events.resume", "session": sid, "after_seq": 0})
            mine = await a.event("candidates.assigned")
            a_id, order_a = mine["data"]["evaluator"], mine["data"]["order"]
            for i, c in enumerate(order_a):
                await a.result({"type": "score.submit", "session": sid, "candidate": c,
                                "score_id": f"a{i}", "scores": {PAPER[0]: 5 + i, PAPER[1]: 3}})
            while len([e for e in a.events if e["name"] == "score.accepted"]) < 3:
                await a.pump()
            last_seen = max(e["seq"] for e in a.events)
            await a.close()
            # While a is away, b finishes the generation: a misses generation.completed,
            # generation.started and its own candidates.assigned.
            order_b = (await b.event("candidates.assigned"))["data"]["order"]
            for i, c in enumerate(order_b):
                await b.result({"type": "score.submit", "session": sid, "candidate": c,
                                "score_id": f"b{i}", "scores": {PAPER[0]: 4, PAPER[1]: 6 + i}})
            await b.event("generation.started", generation=1)
            a2 = await Client.open(self.server.ws, a_token, "evaluator")
            resumed = await a2.result({"type": "events.resume", "session": sid, "after_seq": last_seen})
            missed = list(a2.events)
            seqs = [e["seq"] for e in missed]
            self.assertEqual(seqs, sorted(set(seqs)))
            self.assertTrue(all(s > last_seen for s in seqs))
            names = [e["name"] for e in missed]
            self.assertIn("generation.completed", names)
            self.assertIn("generation.started", names)
            self.assertIn("candidates.assigned", names)
            # b's private events (its assignments and score progress) are not a's.
            private = [e for e in missed if e["name"] in ("candidates.assigned", "score.accepted")]
            self.assertTrue(private)
            self.assertTrue(all(e["data"]["evaluator"] == a_id for e in private))
            self.assertEqual(resumed["through"], resumed["last_seq"])
            # New events follow, none repeated.
            order = [e for e in missed if e["name"] == "candidates.assigned"][-1]["data"]["order"]
            await a2.result({"type": "score.submit", "session": sid, "candidate": order[0],
                             "score_id": "a-next", "scores": {PAPER[0]: 9, PAPER[1]: 9}})
            fresh = await a2.event("score.accepted", candidate=order[0])
            self.assertGreater(fresh["seq"], max(seqs))
            beyond = await a2.request({"type": "events.resume", "session": sid, "after_seq": 10 ** 9})
            self.assertEqual((beyond["code"], beyond["field"]), ("bad_request", "after_seq"))
            for c in (op, b, a2):
                await c.close()
        run(body())

    # --- what a client written from docs/PROTOCOL.md alone relies on -----------------------------

    async def panel(self, op, sid, names):
        """Invited evaluators, connected and subscribed: (invitation, client) pairs."""
        judges = []
        for name in names:
            invitation = await self.invite(op, sid, name)
            c = await Client.open(self.server.ws, invitation["token"], "evaluator")
            await c.result({"type": "events.resume", "session": sid, "after_seq": 0})
            judges.append((invitation, c))
        return judges

    def test_welcome_tells_an_evaluator_its_own_id(self):
        async def body():
            op = await self.operator()
            self.assertNotIn("evaluator", op.welcome)
            self.assertNotIn("session", op.welcome)
            sid = await self.new_session(op)
            invitation = await self.invite(op, sid, "ida")
            ev = await Client.open(self.server.ws, invitation["token"], "evaluator")
            self.assertEqual((ev.welcome["session"], ev.welcome["evaluator"]), (sid, invitation["invite"]))
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            await ev.result({"type": "events.resume", "session": sid, "after_seq": 0})
            # The id events name this evaluator by.
            assigned = await ev.event("candidates.assigned")
            self.assertEqual(assigned["data"]["evaluator"], ev.welcome["evaluator"])
            for c in (ev, op):
                await c.close()
        run(body())

    def test_score_ids_are_each_evaluators_own(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op, population=3)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            (_, a), (_, b) = await self.panel(op, sid, ["a", "b"])
            orders = [(await c.event("candidates.assigned"))["data"]["order"] for c in (a, b)]

            def score(order, k, score_id, value=5):
                return {"type": "score.submit", "session": sid, "candidate": order[k],
                        "score_id": score_id, "scores": {PAPER[0]: value, PAPER[1]: value}}
            # Two independent clients numbering their own scores from 1.
            first_a = await a.result(score(orders[0], 0, "1"))
            first_b = await b.result(score(orders[1], 0, "1"))
            self.assertEqual((first_a["score_id"], first_b["score_id"]), ("1", "1"))
            # Within one evaluator a score_id names one score.
            self.assertEqual((await b.result(score(orders[1], 0, "1"))), first_b)
            reused = await b.request(score(orders[1], 1, "1"))
            self.assertEqual((reused["code"], reused["field"]), ("conflict", "score_id"))
            got = await op.result({"type": "session.get", "session": sid})
            self.assertEqual(sorted(e["scores"] for e in got["evaluators"]), [1, 1])
            for c in (a, b, op):
                await c.close()
        run(body())

    def test_revoking_an_evaluator_lets_the_generation_finish_without_its_scores(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op, population=3, generations=2)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            (gone, a), (_, b), (_, c) = await self.panel(op, sid, ["gone", "b", "c"])
            order = (await a.event("candidates.assigned"))["data"]["order"]
            await a.result({"type": "score.submit", "session": sid, "candidate": order[0],
                            "score_id": "a0", "scores": {PAPER[0]: 1, PAPER[1]: 1}})
            for judge in (b, c):
                await score_all(judge, sid, 0, lambda cand: (8, 6))
            waiting = await op.result({"type": "session.get", "session": sid})
            self.assertEqual((waiting["generation"], waiting["best"]), (0, []))
            await op.result({"type": "invite.revoke", "session": sid, "invite": gone["invite"]})
            revoked = await op.event("evaluator.revoked", session=sid)
            self.assertEqual(revoked["data"], {"evaluator": gone["invite"], "generation": 0, "set_aside": 1})
            done = await op.event("generation.completed", session=sid, generation=0)
            for r in done["data"]["results"]:
                self.assertEqual(r["criteria"][PAPER[0]], {"final": 8, "count": 2, "spread": 0})
            await op.event("generation.started", session=sid, generation=1)
            # Its score stays in the record, marked; generation 1 is not given to it.
            got = await op.result({"type": "session.get", "session": sid})
            mine = next(e for e in got["evaluators"] if e["evaluator"] == gone["invite"])
            self.assertEqual((mine["name"], mine["revoked"], mine["scores"], mine["not_counted_from"], mine["of"]),
                             ("gone", True, 1, 0, 0))
            status, _, csv_text = self.server.http(f"/sessions/{sid}/scores.csv", OPERATOR)
            self.assertEqual(status, 200)
            rows = list(csv.DictReader(io.StringIO(csv_text.decode())))
            self.assertEqual([(r["evaluator"], r["score_id"]) for r in rows if r["evaluator"] == gone["invite"]],
                             [(gone["invite"], "a0")])
            status, _, report = self.server.http(f"/sessions/{sid}/report.json", OPERATOR)
            self.assertEqual(json.loads(report)["revoked"], {gone["invite"]: 0})
            for judge in (b, c):
                await score_all(judge, sid, 1, lambda cand: (5, 5))
            await op.event("session.finished", session=sid)
            for client in (b, c, op):
                await client.close()
            return sid
        sid = run(body())
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)
        self.assertIn("every digest matches", replay.stdout)

    def test_an_evaluator_revises_its_own_score_while_the_generation_is_open(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op, population=3, generations=2)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            (_, a), (_, b) = await self.panel(op, sid, ["a", "b"])
            orders = [(await c.event("candidates.assigned"))["data"]["order"] for c in (a, b)]

            def score(order, k, score_id, value, **extra):
                return {"type": "score.submit", "session": sid, "candidate": order[k],
                        "score_id": score_id, "scores": {PAPER[0]: value, PAPER[1]: value}, **extra}
            await a.result(score(orders[0], 0, "a1", 2))
            await b.result(score(orders[1], 0, "b1", 6))
            # Revise own: a new version under a new score_id, announced with what it revises,
            # idempotent by that score_id, and counted once.
            revised = score(orders[0], 0, "a1r", 9, revises="a1")
            first = await a.result(revised)
            self.assertEqual(await a.result(revised), first)
            accepted = await a.event("score.accepted", score_id="a1r")
            self.assertEqual((accepted["data"]["revises"], accepted["data"]["done"]), ("a1", 1))
            got = await a.result({"type": "session.get", "session": sid})
            mine = next(c for c in got["candidates"] if c["candidate"] == orders[0][0])
            self.assertEqual(mine["score"], {"score_id": "a1r", "scores": {PAPER[0]: 9, PAPER[1]: 9},
                                             "comment": ""})
            got = await op.result({"type": "session.get", "session": sid})
            self.assertEqual(next(e for e in got["evaluators"] if e["name"] == "a")["scores"], 1)
            # Revise another's: b's score_id is not among a's scores.
            other = await a.request(score(orders[0], 0, "a1x", 3, revises="b1"))
            self.assertEqual((other["code"], other["field"]), ("not_found", "revises"))
            # A superseded version, or another candidate, is refused too.
            stale = await a.request(score(orders[0], 0, "a1y", 3, revises="a1"))
            self.assertEqual((stale["code"], stale["field"]), ("conflict", "revises"))
            elsewhere = await a.request(score(orders[0], 1, "a1z", 3, revises="a1r"))
            self.assertEqual((elsewhere["code"], elsewhere["field"]), ("bad_request", "candidate"))
            # Both finish the generation: the revised candidate's result rests on a's latest
            # version and b's score, one each.
            for k in (1, 2):
                await a.result(score(orders[0], k, f"a{k + 1}", 5))
                await b.result(score(orders[1], k, f"b{k + 1}", 5))
            done = await op.event("generation.completed", session=sid, generation=0)
            result = next(r for r in done["data"]["results"] if r["candidate"] == orders[0][0])
            b_value = 6 if orders[1][0] == orders[0][0] else 5
            self.assertEqual(result["criteria"][PAPER[0]]["count"], 2)
            self.assertAlmostEqual(result["criteria"][PAPER[0]]["final"], (9 + b_value) / 2)
            # Revise after the generation closed: refused with its own code.
            late = await a.request(score(orders[0], 0, "a1late", 1, revises="a1r"))
            self.assertEqual((late["code"], late["field"]), ("generation_closed", "revises"))
            # The export has both versions with their times, and says which one counts.
            status, _, csv_text = self.server.http(f"/sessions/{sid}/scores.csv", OPERATOR)
            self.assertEqual(status, 200)
            rows = [r for r in csv.DictReader(io.StringIO(csv_text.decode()))
                    if r["candidate"] == orders[0][0] and r["evaluator_name"] == "a"]
            self.assertEqual([(r["score_id"], r["revises"], r["latest"]) for r in rows],
                             [("a1", "", "0"), ("a1r", "a1", "1")])
            self.assertTrue(all(r["stored_at"] for r in rows))
            status, _, report = self.server.http(f"/sessions/{sid}/report.json", OPERATOR)
            revisions = json.loads(report)["revisions"]
            self.assertEqual(len(revisions), 1)
            self.assertEqual([(v["score_id"], v["counts"]) for v in revisions[0]["versions"]],
                             [("a1", False), ("a1r", True)])
            self.assertTrue(all(v["stored_at"] for v in revisions[0]["versions"]))
            for client in (a, b, op):
                await client.close()
            return sid, result["fitness"]
        sid, fitness = run(body())
        # The journal replays the revision: the same digests, so the same fitness.
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)
        self.assertIn("every digest matches", replay.stdout)

    def test_the_operator_sees_who_is_invited_and_has_not_joined(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op)
            ida = await self.invite(op, sid, "ida")
            await self.invite(op, sid, "jun")
            gone = await self.invite(op, sid, "gone")
            await op.result({"type": "invite.revoke", "session": sid, "invite": gone["invite"]})
            ev = await Client.open(self.server.ws, ida["token"], "evaluator")
            # Another operator connection (another browser) sees the same list: the server keeps it.
            other = await self.operator()
            got = await other.result({"type": "session.get", "session": sid})
            self.assertEqual([i["name"] for i in got["invited"]], ["jun"])
            self.assertRegex(got["invited"][0]["invited_at"], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d")
            self.assertIn(ida["invite"], got["panel"])
            # An evaluator does not see the list.
            mine = await ev.result({"type": "session.get", "session": sid})
            self.assertNotIn("invited", mine)
            for c in (ev, other, op):
                await c.close()
        run(body())

    def test_scores_are_json_integers_and_name_every_criterion(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            ((_, ev),) = await self.panel(op, sid, ["int"])
            order = (await ev.event("candidates.assigned"))["data"]["order"]

            def submit(k, scores, score_id):
                return {"type": "score.submit", "id": f"q{score_id}", "session": sid, "candidate": order[k],
                        "score_id": score_id, "scores": scores}
            # JSON does not tell 7 from 7.0, and neither do the schema or the server.
            whole = submit(0, {PAPER[0]: 7.0, PAPER[1]: 3}, "w")
            check_schema(whole)
            self.assertEqual((await ev.request(whole))["type"], "result")
            accepted = await ev.event("score.accepted", candidate=order[0])
            self.assertEqual(accepted["data"]["done"], 1)
            # A fraction is no integer: the schema and the server both refuse it.
            fraction = submit(1, {PAPER[0]: 7.5, PAPER[1]: 3}, "f")
            with self.assertRaises(jsonschema.ValidationError):
                check_schema(fraction)
            refused = await ev.request(fraction)
            self.assertEqual((refused["code"], refused["field"]), ("bad_request", "scores." + PAPER[0]))
            # Every criterion in one score.submit: one alone is refused, naming the missing one.
            partial = await ev.request(submit(1, {PAPER[1]: 3}, "p"))
            self.assertEqual((partial["code"], partial["field"]), ("bad_request", "scores." + PAPER[0]))
            got = await ev.result({"type": "session.get", "session": sid})
            self.assertEqual([c["candidate"] for c in got["candidates"] if c["scored"]], [order[0]])
            for c in (ev, op):
                await c.close()
        run(body())

    def test_generations_count_from_zero_and_a_late_joiner_gets_the_current_one(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op, population=3, generations=2)
            created = await op.result({"type": "session.get", "session": sid})
            self.assertEqual((created["phase"], created["generation"]), ("created", -1))
            listed = next(s for s in (await op.result({"type": "session.list"}))["sessions"] if s["session"] == sid)
            self.assertEqual(listed["generation"], -1)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            started = await op.event("generation.started", session=sid)
            self.assertEqual(started["data"]["generation"], 0)
            ((_, early),) = await self.panel(op, sid, ["early"])
            await score_all(early, sid, 0, lambda cand: (6, 6))
            second = await op.event("generation.started", session=sid, generation=1)
            # Joining in the middle of a session: given the generation under way, in full.
            ((_, late),) = await self.panel(op, sid, ["late"])
            assigned = await late.event("candidates.assigned")
            self.assertEqual(assigned["data"]["generation"], 1)
            self.assertEqual(sorted(assigned["data"]["order"]),
                             sorted(c["candidate"] for c in second["data"]["candidates"]))
            mine = await late.result({"type": "session.get", "session": sid})
            self.assertEqual((mine["generation"], len(mine["candidates"])), (1, 3))
            for c in (early, late, op):
                await c.close()
        run(body())

    def test_the_error_codes_the_spec_names(self):
        async def body():
            # A hello without a token, or with an empty one, is a malformed hello: bad_request
            # naming the token, and the connection stays open for a proper one.
            c = await Client.open(self.server.ws)
            for hello in ({"type": "hello", "protocol": 1}, {"type": "hello", "protocol": 1, "token": ""}):
                reply = await c.request(hello)
                self.assertEqual((reply["code"], reply["field"]), ("bad_request", "token"))
            self.assertEqual((await c.result({"type": "hello", "protocol": 1, "token": OPERATOR}))["role"], "operator")
            # A second hello on the same connection: conflict, and the connection goes on.
            self.assertEqual((await c.request({"type": "hello", "protocol": 1, "token": OPERATOR}))["code"], "conflict")
            op = c
            no_space = await op.request({"type": "session.create", "space": "nowhere", "limbs": self.limbs[:1],
                                         "population": 2, "generations": 1, "seed": 1})
            self.assertEqual((no_space["code"], no_space["field"]), ("not_found", "space"))
            sid = await self.new_session(op)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            ((_, ev),) = await self.panel(op, sid, ["codes"])
            unknown = await ev.request({"type": "score.submit", "session": sid, "candidate": "nobody",
                                        "score_id": "u", "scores": {PAPER[0]: 5, PAPER[1]: 5}})
            self.assertEqual((unknown["code"], unknown["field"]), ("not_found", "candidate"))
            last = (await ev.result({"type": "session.get", "session": sid}))["last_seq"]
            beyond = await ev.request({"type": "events.resume", "session": sid, "after_seq": last + 1})
            self.assertEqual((beyond["code"], beyond["field"]), ("bad_request", "after_seq"))
            at_end = await ev.result({"type": "events.resume", "session": sid, "after_seq": last})
            self.assertEqual((at_end["sent"], at_end["more"]), (0, False))
            for client in (ev, op):
                await client.close()
        run(body())

    def test_spread_and_fitness_are_computed_as_the_spec_says(self):
        async def body():
            op = await self.operator()
            sid = await self.new_session(op, population=2, generations=1)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            judges = await self.panel(op, sid, ["x", "y", "z", "w"])
            # Per judge: (retention, innovation), the same for both candidates.
            given = [(2, 4), (5, 4), (9, 10), (6, 1)]
            for (_, judge), values in zip(judges, given):
                await score_all(judge, sid, 0, lambda cand, v=values: v)
            done = await op.event("generation.completed", session=sid)

            def expected(values):
                values = sorted(values)
                kept = values[1:-1] if len(values) >= 3 else values
                mean = sum(values) / len(values)
                spread = (sum((v - mean) ** 2 for v in values) / (len(values) - 1)) ** 0.5
                return sum(kept) / len(kept), spread
            retention, innovation = expected([g[0] for g in given]), expected([g[1] for g in given])
            for r in done["data"]["results"]:
                for name, (final, spread) in ((PAPER[0], retention), (PAPER[1], innovation)):
                    self.assertAlmostEqual(r["criteria"][name]["final"], final)
                    self.assertAlmostEqual(r["criteria"][name]["spread"], spread)
                    self.assertEqual(r["criteria"][name]["count"], 4)
                self.assertAlmostEqual(r["fitness"], (retention[0] + innovation[0]) / 2)
            for _, judge in judges:
                await judge.close()
            await op.close()
        run(body())

    # --- malformed input and limits -------------------------------------------------------------

    def test_malformed_table_gets_typed_errors_and_the_server_goes_on(self):
        table = json.loads((SOURCE / "tests" / "protocol" / "malformed.json").read_text())

        async def body():
            op = await self.operator()
            for case in table:
                if case["code"] == "version_unsupported":
                    continue  # closes the connection; tested on its own
                await op.ws.send(case["frame"])
                reply = await op.frame()
                while reply["type"] == "event":
                    reply = await op.frame()
                self.assertEqual(reply["type"], "error", case["label"])
                self.assertEqual(reply["code"], case["code"], case["label"])
                if case["field"]:
                    self.assertEqual(reply.get("field"), case["field"], case["label"])
                self.assertTrue(reply["message"], case["label"])
                self.assertIn("sessions", await op.result({"type": "session.list"}), case["label"])
            await op.close()
        run(body())

    def test_binary_oversize_and_huge_frames(self):
        async def body():
            op = await self.operator()
            await op.ws.send(b"\x00\x01binary")
            reply = await op.frame()
            self.assertEqual((reply["type"], reply["code"], reply["id"]), ("error", "bad_request", None))
            big = json.dumps({"type": "session.list", "id": "big", "pad": "x" * 70000})
            await op.ws.send(big)
            reply = await op.frame()  # not read far enough to know its id
            self.assertEqual((reply["code"], reply["id"]), ("too_large", None))
            self.assertIn("sessions", await op.result({"type": "session.list"}))
            # Beyond what the server reads at all: the connection is closed with 1009.
            with self.assertRaises(websockets.exceptions.ConnectionClosed):
                await op.ws.send("x" * (2 << 20))
                while True:
                    await op.frame()
            self.assertEqual(op.ws.close_code, 1009)
            self.assertEqual(self.server.http("/healthz")[0], 200)
        run(body())

    def test_flood_is_rate_limited_and_the_connection_recovers(self):
        async def body():
            op = await self.operator()
            n = 600
            for i in range(n):
                await op.ws.send(json.dumps({"type": "session.list", "id": f"f{i}"}))
            codes = []
            while len(codes) < n:
                m = await op.pump()
                if m["type"] != "event":
                    codes.append(m.get("code", "ok"))
            self.assertIn("rate_limited", codes)
            self.assertIn("ok", codes)
            await asyncio.sleep(1.2)  # let the allowance refill
            self.assertIn("sessions", await op.result({"type": "session.list"}))
            await op.close()
        run(body())

    def test_a_write_the_database_refuses_is_internal_and_changes_nothing(self):
        async def body():
            op = await self.operator()
            sid, judge, ev = await self.running_with_judge(op)
            first = (await ev.result({"type": "session.get", "session": sid}))["candidates"][0]["candidate"]
            score = {"type": "score.submit", "session": sid, "candidate": first, "score_id": "locked-1",
                     "scores": {PAPER[0]: 6, PAPER[1]: 5}}
            # Another program holds the database's write lock past the server's busy timeout.
            lock = sqlite3.connect(self.db, timeout=0, isolation_level=None)
            lock.execute("BEGIN EXCLUSIVE")
            try:
                refused = await ev.request(score)
            finally:
                lock.execute("ROLLBACK")
                lock.close()
            self.assertEqual(refused["code"], "internal", refused)
            self.assertIn("nothing was changed", refused["message"])
            got = await ev.result({"type": "session.get", "session": sid})
            self.assertFalse(next(c for c in got["candidates"] if c["candidate"] == first)["scored"])
            # The same score again, once the database takes writes: stored, and only once.
            self.assertEqual((await ev.result(score))["score_id"], "locked-1")
            got = await ev.result({"type": "session.get", "session": sid})
            self.assertTrue(next(c for c in got["candidates"] if c["candidate"] == first)["scored"])
            status, _, csv_text = self.server.http(f"/sessions/{sid}/scores.csv", OPERATOR)
            self.assertEqual(len(csv_text.decode().strip().splitlines()), 2)
            await ev.close()
            await op.close()
        run(body())

    def test_health_metrics_and_static_pages(self):
        status, ctype, body = self.server.http("/healthz")
        self.assertEqual((status, json.loads(body)["status"]), (200, "ok"))
        status, ctype, body = self.server.http("/metrics")
        text = body.decode()
        self.assertEqual(status, 200)
        for name in ("odori_connections", "odori_messages_total", "odori_errors_total",
                     "odori_scores_total", "odori_render_queue", "odori_request_seconds_bucket",
                     "odori_commit_seconds_bucket", "odori_writer_checkpoint_seconds_count"):
            self.assertIn(name, text)
        # The one render worker draws in a process of its own.
        self.assertIn("\nodori_render_worker_processes 1\n", text)
        self.assertEqual(self.server.http("/")[0], 200)
        self.assertEqual(self.server.http("/../etc/passwd")[0] in (400, 404), True)
        self.assertEqual(self.server.http("/nothing-here.js")[0], 404)


def raw_websocket(port):
    """A bare RFC 6455 client socket after the handshake: it never answers pings or reads."""
    s = socket.create_connection(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall((f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
               f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
    response = b""
    while b"\r\n\r\n" not in response:
        response += s.recv(4096)
    assert b" 101 " in response.split(b"\r\n")[0], response
    return s


def masked_text(payload):
    data = payload.encode()
    mask = os.urandom(4)
    header = bytes([0x81])
    if len(data) < 126:
        header += bytes([0x80 | len(data)])
    else:
        header += bytes([0x80 | 126]) + struct.pack("!H", len(data))
    return header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data))


class Limits(unittest.TestCase):
    """A server with a short idle timeout, a small outgoing queue and no rate limit to speak of."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.db = os.path.join(cls.tmp.name, "odori.sqlite")
        subprocess.run([ODORI, "space", "demo", "--db", cls.db], check=True, capture_output=True)
        cls.server = Server(cls.db, "--render-workers", "0", "--idle-timeout", "2",
                            "--max-queued", "8", "--max-rate", "100000").start()

    @classmethod
    def tearDownClass(cls):
        code, out = cls.server.terminate()
        assert code == 0, out
        cls.tmp.cleanup()

    def test_silent_connection_is_closed_without_a_close_frame(self):
        s = raw_websocket(self.server.port)
        s.settimeout(60)
        received = b""
        while True:  # pings arrive and go unanswered; then the server closes
            chunk = s.recv(4096)
            if not chunk:
                break
            received += chunk
        self.assertTrue(received.startswith(b"\x89"), received[:8])  # a ping came first
        # Only pings (unmasked, short): the connection ends with TCP's close, no close frame.
        opcodes, at = [], 0
        while at + 2 <= len(received):
            opcodes.append(received[at] & 0x0F)
            at += 2 + (received[at + 1] & 0x7F)
        self.assertEqual(at, len(received))
        self.assertTrue(opcodes and set(opcodes) == {0x9}, opcodes)
        s.close()

    def test_pictures_on_a_server_that_draws_none_are_503(self):
        async def body():
            op = await Client.open(self.server.ws, OPERATOR, "operator")
            with sqlite3.connect(self.db) as c:
                space = c.execute("SELECT name FROM space").fetchone()[0]
                limbs = [r[0] for r in c.execute("SELECT name FROM limb WHERE constrained = 0 ORDER BY idx")]
            sid = (await op.result({"type": "session.create", "space": space, "limbs": limbs[:1],
                                    "population": 2, "generations": 1, "seed": 1}))["session"]
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            started = await op.event("generation.started", session=sid)
            await op.close()
            return started["data"]["candidates"][0]["image"]
        image = run(body())
        status, _, text = self.server.http(image, OPERATOR)
        self.assertEqual(status, 503)
        self.assertIn(b"rendering is off", text)

    def test_client_that_does_not_read_is_dropped(self):
        s = raw_websocket(self.server.port)
        s.settimeout(60)
        hello = masked_text(json.dumps({"type": "hello", "id": "h", "protocol": 1, "token": OPERATOR}))
        request = masked_text(json.dumps({"type": "session.list", "id": "x" * 60}))
        s.sendall(hello)
        dropped = False
        try:
            for _ in range(200000):
                s.sendall(request)
        except (BrokenPipeError, ConnectionResetError):
            dropped = True
        if not dropped:  # everything was sent; the server must still have closed it
            s.shutdown(socket.SHUT_WR)
            while s.recv(1 << 16):
                pass
            dropped = True
        self.assertTrue(dropped)
        s.close()
        status, _, body = self.server.http("/healthz")
        self.assertEqual(status, 200)


async def finished_posture_session(server, op, space, limbs):
    """A posture session scored to its end by one evaluator, who is returned: it leaves scored
    postures in the space to compose routines from."""
    posture_sid = (await op.result({"type": "session.create", "space": space, "limbs": limbs[:2],
                                    "population": 3, "generations": 1, "seed": 2}))["session"]
    await op.result({"type": "session.control", "session": posture_sid, "action": "start"})
    judge = await op.result({"type": "invite.create", "session": posture_sid, "name": "j"})
    scorer = await Client.open(server.ws, judge["token"], "evaluator")
    await scorer.result({"type": "events.resume", "session": posture_sid, "after_seq": 0})
    await score_all(scorer, posture_sid, 0, lambda c: (6, 4))
    await op.event("session.finished", session=posture_sid)
    return scorer


def write_clicks(path, bpm, seconds, rate=22050):
    """A mono 16-bit WAV of short 1 kHz clicks on every beat: music whose beats are known."""
    import math
    import wave
    samples = [0.0] * int(seconds * rate)
    for k in range(int(seconds * bpm / 60)):
        start = int(k * 60 / bpm * rate)
        for i in range(int(0.03 * rate)):
            if start + i < len(samples):
                samples[start + i] = math.sin(2 * math.pi * 1000 * i / rate) * math.exp(-i / (0.005 * rate))
    with wave.open(path, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(b"".join(struct.pack("<h", int(0.8 * 32767 * x)) for x in samples))


async def score_all(client, sid, generation, scores_for):
    """Scores every candidate assigned to this evaluator in `generation`."""
    assigned = await client.event("candidates.assigned", generation=generation)
    acked = []
    for c in assigned["data"]["order"]:
        a, b = scores_for(c)
        reply = await client.request({"type": "score.submit", "session": sid, "candidate": c,
                                      "score_id": f"{c}-{client.welcome['session']}-{a}{b}",
                                      "scores": {PAPER[0]: a, PAPER[1]: b}})
        assert reply["type"] == "result", reply
        acked.append(c)
    return acked


class WholeSession(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.db = os.path.join(self.tmp.name, "odori.sqlite")
        subprocess.run([ODORI, "space", "demo", "--db", self.db], check=True, capture_output=True)
        with sqlite3.connect(self.db) as c:
            self.space = c.execute("SELECT name FROM space").fetchone()[0]
            self.limbs = [r[0] for r in c.execute(
                "SELECT name FROM limb WHERE constrained = 0 ORDER BY idx")]

    def tearDown(self):
        self.tmp.cleanup()

    def test_scripted_panel_replay_and_export(self):
        server = Server(self.db, "--render-workers", "0").start()

        async def body():
            op = await Client.open(server.ws, OPERATOR, "operator")
            sid = (await op.result({"type": "session.create", "space": self.space, "limbs": self.limbs[:2],
                                    "population": 4, "generations": 3, "seed": 11, "panel": 3}))["session"]
            tokens = [(await op.result({"type": "invite.create", "session": sid, "name": f"judge {i}"}))["token"]
                      for i in range(3)]
            judges = [await Client.open(server.ws, t, "evaluator") for t in tokens]
            for j in judges:
                await j.result({"type": "events.resume", "session": sid, "after_seq": 0})
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            for g in range(3):
                for k, j in enumerate(judges):
                    await score_all(j, sid, g, lambda c, k=k: (1 + (hash(c) + k) % 10, 1 + (len(c) * 3 + k) % 10))
                done = await op.event("generation.completed", generation=g)
                results = done["data"]["results"]
                self.assertEqual(len(results), 4)
                for r in results:
                    for name in PAPER:
                        self.assertEqual(r["criteria"][name]["count"], 3)
                self.assertEqual([r["fitness"] for r in results],
                                 sorted((r["fitness"] for r in results), reverse=True))
            finished = await op.event("session.finished")
            self.assertEqual(len(finished["data"]["best"]), 3)
            for c in [op, *judges]:
                await c.close()
            return sid

        sid = run(body())
        code, out = server.terminate()
        self.assertEqual(code, 0, out)
        # The best postures are in the space, with their aesthetic value.
        with sqlite3.connect(self.db) as c:
            rows = c.execute("SELECT name, aesthetic FROM posture WHERE name LIKE ?", (sid + " %",)).fetchall()
        self.assertEqual(len(rows), 3)
        self.assertTrue(all(a is not None for _, a in rows))
        # Replay checks every digest; export writes every raw score.
        out_dir = os.path.join(self.tmp.name, "export")
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db, "--export", out_dir],
                                capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)
        self.assertIn("every digest matches", replay.stdout)
        csv = pathlib.Path(out_dir, "scores.csv").read_text().splitlines()
        self.assertEqual(len(csv), 1 + 3 * 4 * 3)
        self.assertTrue(csv[0].startswith("generation,candidate,evaluator"))
        report = json.loads(pathlib.Path(out_dir, "report.json").read_text())
        self.assertEqual(len(report["generations"]), 3)
        # The paper's per-limb report of the new elements, in the export and after replay.
        self.assertTrue(report["new_elements"])
        for limb in report["new_elements"]:
            self.assertEqual(limb["human_ratings"], 3 * limb["candidates"])
            for value in limb["mean"].values():
                self.assertTrue(1 <= value <= 10)
            self.assertIn(f"new elements of {limb['limb']}", replay.stdout)
        self.assertTrue(any(limb["candidates"] > 0 for limb in report["new_elements"]))
        # The panel's agreement over the session, by every statistic, in both.
        for name, statistics in report["panel_agreement"].items():
            self.assertEqual(set(statistics), {"alpha", "alpha_ordinal", "icc_single", "icc_average", "icc_candidates"})
            self.assertEqual(statistics["icc_candidates"], 3 * 4)
            self.assertIn(f"panel agreement on {name}: alpha", replay.stdout)
        self.assertTrue(pathlib.Path(out_dir, "scores.png").read_bytes().startswith(b"\x89PNG"))
        # Its scored postures compose a routine (Sarsa + Softmax), checked in Bullet, that
        # joins the space and exports for Webots.
        composed = subprocess.run([ODORI, "compose", "--db", self.db, "--name", "composed", "--keep-if-it-falls"],
                                  capture_output=True, text=True)
        self.assertEqual(composed.returncode, 0, composed.stderr)
        self.assertIn("composed composed from 3 scored postures", composed.stdout)
        self.assertIn("in Bullet:", composed.stdout)
        self.assertIn("variety:", composed.stdout)
        self.assertIn("beat alignment", composed.stdout)
        # Six postures: the repeat cost keeps the routine from rocking between two (the start and
        # all three scored postures are danced); without it, Sarsa's values alone choose.
        def distinct(name, *extra):
            run = subprocess.run([ODORI, "compose", "--db", self.db, "--name", name, "--length", "6",
                                  "--no-check", *extra], capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            return int(re.search(r"variety: (\d+) distinct postures of 6", run.stdout).group(1))
        self.assertGreaterEqual(distinct("varied"), 4)
        self.assertLessEqual(distinct("plain", "--repeat-cost", "0"), distinct("varied-again"))
        again = subprocess.run([ODORI, "compose", "--db", self.db, "--name", "composed"], capture_output=True, text=True)
        self.assertEqual(again.returncode, 1)
        self.assertIn("already has a routine of that name", again.stderr)
        motion = os.path.join(self.tmp.name, "composed.motion")
        exported = subprocess.run([ODORI, "space", "export-routine", "composed", "--db", self.db, "--out", motion],
                                  capture_output=True, text=True)
        self.assertEqual(exported.returncode, 0, exported.stderr)
        self.assertTrue(pathlib.Path(motion).read_text().startswith("#WEBOTS_MOTION"))
        # A tampered journal is caught, naming the command.
        with sqlite3.connect(self.db) as c:
            c.execute("UPDATE session_command SET digest = '0000000000000000' WHERE session = ? AND ordinal = 9", (sid,))
        tampered = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(tampered.returncode, 1)
        self.assertIn("command 9", tampered.stderr)
        self.assertIn("diverges", tampered.stderr)

    def test_sigkill_mid_generation_loses_no_acknowledged_score(self):
        server = Server(self.db, "--render-workers", "0").start()

        async def first_half():
            op = await Client.open(server.ws, OPERATOR, "operator")
            sid = (await op.result({"type": "session.create", "space": self.space, "limbs": self.limbs[:2],
                                    "population": 4, "generations": 2, "seed": 5, "panel": 2}))["session"]
            tokens = [(await op.result({"type": "invite.create", "session": sid, "name": f"j{i}"}))["token"]
                      for i in range(2)]
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            j0 = await Client.open(server.ws, tokens[0], "evaluator")
            await j0.result({"type": "events.resume", "session": sid, "after_seq": 0})
            order = (await j0.event("candidates.assigned"))["data"]["order"]
            acked = []
            for i, c in enumerate(order[:3]):
                reply = await j0.request({"type": "score.submit", "session": sid, "candidate": c,
                                          "score_id": f"s{i}", "scores": {PAPER[0]: 6, PAPER[1]: 2 + i}})
                self.assertEqual(reply["type"], "result")
                acked.append(c)
            return sid, tokens, order, acked

        sid, tokens, order, acked = run(first_half())
        server.kill()  # SIGKILL: no chance to flush anything
        server = Server(self.db, "--render-workers", "0").start()

        async def second_half():
            j0 = await Client.open(server.ws, tokens[0], "evaluator")
            state = await j0.result({"type": "session.get", "session": sid})
            self.assertEqual(state["phase"], "running")
            self.assertEqual(state["generation"], 0)
            scored = {c["candidate"] for c in state["candidates"] if c["scored"]}
            self.assertEqual(scored, set(acked))
            self.assertEqual([c["candidate"] for c in state["candidates"]], order)
            # The same score again is still harmless after the restart.
            again = await j0.request({"type": "score.submit", "session": sid, "candidate": order[0],
                                      "score_id": "s0", "scores": {PAPER[0]: 6, PAPER[1]: 2}})
            self.assertEqual(again["type"], "result")
            await j0.result({"type": "events.resume", "session": sid, "after_seq": 0})
            await j0.request({"type": "score.submit", "session": sid, "candidate": order[3],
                              "score_id": "s3", "scores": {PAPER[0]: 6, PAPER[1]: 9}})
            j1 = await Client.open(server.ws, tokens[1], "evaluator")
            await j1.result({"type": "events.resume", "session": sid, "after_seq": 0})
            await score_all(j1, sid, 0, lambda c: (5, 5))
            started = await j0.event("generation.started", generation=1)
            self.assertEqual(len(started["data"]["candidates"]), 4)
            for c in (j0, j1):
                await c.close()

        run(second_half())
        code, out = server.terminate()
        self.assertEqual(code, 0, out)
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)

    def test_a_routine_session_on_music_shows_videos_with_its_sound(self):
        music = os.path.join(self.tmp.name, "music")
        os.makedirs(music, exist_ok=True)
        write_clicks(os.path.join(music, "clicks.wav"), bpm=120, seconds=10)
        server = Server(self.db, "--render-workers", "1", "--music-dir", music).start()

        async def body():
            op = await Client.open(server.ws, OPERATOR, "operator")
            scorer = await finished_posture_session(server, op, self.space, self.limbs)
            create = {"type": "session.create", "space": self.space, "population": 2,
                      "generations": 1, "seed": 6}
            # A name in the server's music folder, never a path; a missing file is named.
            for name, says in (("../clicks.wav", "no folders"), ("/etc/passwd", "no folders"),
                               ("absent.mp3", "absent.mp3")):
                refused = await op.request({**create, "routines": {"length": 3, "music": name}})
                self.assertEqual((refused["code"], refused["field"]), ("bad_request", "routines.music"))
                self.assertIn(says, refused["message"])
            sid = (await op.result({**create, "routines": {"length": 3, "warmup": 10,
                                                           "music": "clicks.wav"}}))["session"]
            got = await op.result({"type": "session.get", "session": sid})
            self.assertEqual(got["routines"]["music"], "clicks.wav")
            self.assertGreaterEqual(got["routines"]["beats"], 3)
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            await op.event("generation.started", session=sid)
            dancer = await op.result({"type": "invite.create", "session": sid, "name": "d"})
            c = await Client.open(server.ws, dancer["token"], "evaluator")
            mine = await c.result({"type": "session.get", "session": sid})
            image = mine["candidates"][0]["image"]
            self.assertTrue(image.endswith(".mp4"), image)
            status, kind, video = server.http(image, dancer["token"])
            self.assertEqual((status, kind, video[4:8]), (200, "video/mp4", b"ftyp"))
            # H.264 and AAC, the index ahead of the frames (faststart) for playing while loading.
            self.assertIn(b"avc1", video)
            self.assertIn(b"mp4a", video)
            self.assertLess(video.find(b"moov"), video.find(b"mdat"))
            # Byte ranges, which a browser's <video> asks for to seek.
            request = urllib.request.Request(f"http://127.0.0.1:{server.port}{image}",
                                             headers={"Authorization": "Bearer " + dancer["token"],
                                                      "Range": "bytes=100-199"})
            with urllib.request.urlopen(request, timeout=60) as r:
                self.assertEqual(r.status, 206)
                self.assertEqual(r.headers["Content-Range"], f"bytes 100-199/{len(video)}")
                self.assertEqual(r.headers["Accept-Ranges"], "bytes")
                self.assertEqual(r.read(), video[100:200])
            self.assertEqual(server.http(image[:-4] + ".webp", dancer["token"])[0], 404)
            status, _, report = server.http(image[:-4] + ".json", OPERATOR)
            self.assertEqual(json.loads(report)["dance_fit"]["beats_from"], "music")
            for client in (scorer, c, op):
                await client.close()
            return sid

        sid = run(body())
        code, out = server.terminate()
        self.assertEqual(code, 0, out)
        # The beats are journaled: replay makes the same choices without the song.
        os.remove(os.path.join(music, "clicks.wav"))
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)

    def test_a_server_killed_while_dancing_routines_dances_them_again_on_restart(self):
        server = Server(self.db, "--render-workers", "0").start()

        async def interrupted():
            op = await Client.open(server.ws, OPERATOR, "operator")
            scorer = await finished_posture_session(server, op, self.space, self.limbs)
            sid = (await op.result({"type": "session.create", "space": self.space, "population": 2,
                                    "generations": 1, "seed": 8,
                                    "routines": {"length": 3, "step": 0.6, "warmup": 10}}))["session"]
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            for c in (scorer, op):
                await c.close()
            return sid

        sid = run(interrupted())
        server.kill()  # most likely while the routines are being danced
        server = Server(self.db, "--render-workers", "0").start()

        async def resumed():
            op = await Client.open(server.ws, OPERATOR, "operator")
            await op.result({"type": "events.resume", "session": sid, "after_seq": 0})
            started = await op.event("generation.started", session=sid)
            self.assertGreaterEqual(len(started["data"]["candidates"]), 1)
            await op.close()

        run(resumed())
        code, out = server.terminate()
        self.assertEqual(code, 0, out)
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)

    def test_a_server_killed_while_its_machine_learns_teaches_it_again_on_restart(self):
        # The machine evaluator trains away from the service thread; the next generation waits
        # for it. A server stopped before the learning is journaled trains it again on restart.
        server = Server(self.db, "--render-workers", "0").start()

        async def interrupted():
            op = await Client.open(server.ws, OPERATOR, "operator")
            sid = (await op.result({"type": "session.create", "space": self.space, "limbs": self.limbs[:2],
                                    "population": 6, "generations": 2, "seed": 5, "panel": 1,
                                    "machine": {"threshold": 0.6, "min_share": 0.2, "pool": 2,
                                                "vary_first": False}}))["session"]
            token = (await op.result({"type": "invite.create", "session": sid, "name": "j"}))["token"]
            judge = await Client.open(server.ws, token, "evaluator")
            await judge.result({"type": "events.resume", "session": sid, "after_seq": 0})
            await op.result({"type": "session.control", "session": sid, "action": "start"})
            acked = await score_all(judge, sid, 0, lambda c: (1 + len(c) % 10, 1 + (3 * len(c)) % 10))
            return sid, token, acked

        sid, token, acked = run(interrupted())
        server.kill()
        with sqlite3.connect(self.db) as c:
            scores = c.execute("SELECT count(*) FROM session_command WHERE session = ? AND command LIKE '%\"op\":\"score\"%'",
                               (sid,)).fetchone()[0]
        self.assertEqual(scores, len(acked), "every acknowledged score is durable")
        with sqlite3.connect(self.db) as c:
            # Six samples train in milliseconds, so the kill usually lands after the learning was
            # journaled: taking that command away leaves the journal as a kill just before it.
            ordinal, command = c.execute("SELECT ordinal, command FROM session_command WHERE session = ? "
                                         "ORDER BY ordinal DESC LIMIT 1", (sid,)).fetchone()
            if json.loads(command)["op"] == "machine_learned":
                c.execute("DELETE FROM session_command WHERE session = ? AND ordinal = ?", (sid, ordinal))
            else:
                self.assertEqual(json.loads(command)["op"], "score")
        server = Server(self.db, "--render-workers", "0").start()

        async def resumed():
            op = await Client.open(server.ws, OPERATOR, "operator")
            await op.result({"type": "events.resume", "session": sid, "after_seq": 0})
            started = await op.event("generation.started", generation=1)
            self.assertEqual(len(started["data"]["candidates"]), 6)
            judge = await Client.open(server.ws, token, "evaluator")
            await judge.result({"type": "events.resume", "session": sid, "after_seq": 0})
            await score_all(judge, sid, 1, lambda c: (5, 5))
            await op.event("session.finished")
            got = await op.result({"type": "session.get", "session": sid})
            self.assertFalse(got["machine"]["learning"])
            for c in (op, judge):
                await c.close()

        run(resumed())
        code, out = server.terminate()
        self.assertEqual(code, 0, out)
        with sqlite3.connect(self.db) as c:
            learned = [json.loads(r[0])["generation"] for r in c.execute(
                "SELECT command FROM session_command WHERE session = ? AND command LIKE '%machine_learned%' "
                "ORDER BY ordinal", (sid,))]
        self.assertEqual(learned, [0, 1], "each generation's end is learned once, the last one's too")
        replay = subprocess.run([ODORI, "replay", sid, "--db", self.db], capture_output=True, text=True)
        self.assertEqual(replay.returncode, 0, replay.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
