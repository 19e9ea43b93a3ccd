"""`odori client` and `odori bots` against a real `odori serve` on loopback.

Usage: cli_test.py <odori binary>"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ODORI = os.path.abspath(sys.argv[1])
OPERATOR = "cli-test-operator-token-0123456789"


class Cli(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.db = db = os.path.join(cls.tmp.name, "odori.sqlite")
        subprocess.run([ODORI, "space", "demo", "--db", db], check=True, capture_output=True)
        cls.server = subprocess.Popen(
            [ODORI, "serve", "--db", db, "--port", "0", "--render-workers", "0",
             "--operator-token", OPERATOR], stdout=subprocess.PIPE, text=True)
        for line in cls.server.stdout:
            if line.startswith("odori: serving on http://"):
                cls.url = "ws://" + line.split("http://")[1].split()[0] + "/ws"
            if line.startswith("health:"):
                break
        cls.env = dict(os.environ, ODORI_URL=cls.url, ODORI_OPERATOR_TOKEN=OPERATOR)

    @classmethod
    def tearDownClass(cls):
        cls.server.terminate()
        assert cls.server.wait(timeout=60) == 0
        cls.tmp.cleanup()

    def odori(self, *args, stdin=None, env=None):
        return subprocess.run([ODORI, *args], input=stdin, capture_output=True, text=True,
                              env=env or self.env, timeout=300)

    def call(self, kind, fields=None):
        r = self.odori("client", "call", kind, json.dumps(fields or {}))
        return r.returncode, json.loads(r.stdout) if r.stdout else None, r.stderr

    def new_session(self, **extra):
        spaces = self.call("space.list")[1]["result"]["spaces"]
        limbs = [l["limb"] for l in spaces[0]["limbs"] if l["free"]]
        code, reply, _ = self.call("session.create", {
            "space": spaces[0]["space"], "limbs": limbs, "population": 5, "generations": 2,
            "seed": 3, **extra})
        self.assertEqual(code, 0)
        return reply["result"]["session"]

    def test_call_prints_the_reply_and_exits_by_its_type(self):
        code, reply, _ = self.call("session.list")
        self.assertEqual((code, reply["type"]), (0, "result"))
        code, reply, err = self.call("session.get", {"session": "nope"})
        self.assertEqual((code, reply["code"]), (3, "not_found"))
        self.assertIn("no session nope", err)
        r = self.odori("client", "call", "session.get", "[1]")
        self.assertEqual(r.returncode, 1)
        self.assertIn("must be a JSON object", r.stderr)

    def test_a_bad_token_or_address_is_named(self):
        r = self.odori("client", "--token", "not-a-real-token", "call", "session.list")
        self.assertEqual(r.returncode, 1)
        self.assertIn("unauthorized", r.stderr)
        r = self.odori("client", "--url", "ws://127.0.0.1:1/ws", "call", "session.list")
        self.assertEqual(r.returncode, 1)
        self.assertIn("127.0.0.1:1", r.stderr)
        env = {k: v for k, v in self.env.items() if k != "ODORI_OPERATOR_TOKEN"}
        r = self.odori("client", "call", "session.list", env=env)
        self.assertIn("--token", r.stderr)

    def test_script_runs_one_request_per_line(self):
        session = self.new_session()
        script = "\n".join([
            "# start, then look",
            json.dumps({"type": "session.control", "session": session, "action": "start"}),
            "",
            json.dumps({"type": "session.get", "session": session}),
            json.dumps({"type": "session.control", "session": session, "action": "start"}),
        ])
        r = self.odori("client", "script", stdin=script)
        self.assertEqual(r.returncode, 3, r.stderr)  # the second start is a conflict
        lines = [json.loads(l) for l in r.stdout.splitlines()]
        replies = [m for m in lines if m["type"] != "event"]
        self.assertEqual([m["type"] for m in replies], ["result", "result", "error"])
        self.assertEqual(replies[1]["result"]["phase"], "running")
        self.assertEqual(replies[2]["code"], "conflict")

    def test_bots_score_a_session_to_the_end_while_watch_sees_it(self):
        session = self.new_session()
        self.assertEqual(self.call("session.control", {"session": session, "action": "start"})[0], 0)
        watch = subprocess.Popen([ODORI, "client", "watch", session, "--until-over"],
                                 stdout=subprocess.PIPE, text=True, env=self.env)
        r = self.odori("bots", "--session", session, "--count", "3", "--seed", "4")
        self.assertEqual(r.returncode, 0, r.stderr)
        report = json.loads(r.stdout)
        self.assertEqual(report["scores"], 3 * 5 * 2)
        self.assertTrue(all(b["error"] is None and b["generations"] == 2 for b in report["bots"]))
        out, _ = watch.communicate(timeout=120)
        names = [json.loads(l)["name"] for l in out.splitlines()]
        self.assertEqual(names[0], "session.started")
        self.assertEqual(names[-1], "session.finished")
        self.assertEqual(names.count("score.accepted"), 30)
        got = self.call("session.get", {"session": session})[1]["result"]
        self.assertEqual(got["phase"], "finished")
        self.assertEqual(sorted(e["scores"] for e in got["evaluators"]), [10, 10, 10])

    def test_bots_score_hidden_references_and_repeats_too(self):
        session = self.new_session(reference=True, repeats=1)
        self.call("session.control", {"session": session, "action": "start"})
        r = self.odori("bots", "--session", session, "--count", "3", "--seed", "5")
        self.assertEqual(r.returncode, 0, r.stderr)
        # Per bot: 5 candidates and the reference, then 5, the reference and one repeat.
        self.assertEqual(json.loads(r.stdout)["scores"], 3 * (6 + 7))
        got = self.call("session.get", {"session": session})[1]["result"]
        self.assertEqual(got["phase"], "finished")
        for e in got["evaluators"]:
            self.assertEqual((e["checks"]["reference_shown"], e["checks"]["repeats"]), (2, 1))

    def test_bots_given_the_database_judge_by_looks_and_keep_the_reference(self):
        # Read from the server's own file, the space tells the bots which elements dancers
        # showed: the hidden reference (the learned base posture) then scores high on retention
        # for every bot, so no screening rule trips.
        session = self.new_session(reference=True, generations=3)
        self.call("session.control", {"session": session, "action": "start"})
        r = self.odori("bots", "--session", session, "--count", "3", "--seed", "6",
                       "--db", self.db)
        self.assertEqual(r.returncode, 0, r.stderr)
        got = self.call("session.get", {"session": session})[1]["result"]
        self.assertEqual(got["phase"], "finished")
        for e in got["evaluators"]:
            self.assertEqual((e["checks"]["reference_shown"], e["checks"]["reference_low"]), (3, 0))
            self.assertEqual(e["checks"]["flags"], [])
        # Bad input is named before anyone is invited.
        r = self.odori("bots", "--session", session, "--db", os.path.join(self.tmp.name, "none"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("no database at", r.stderr)
        r = self.odori("bots", "--session", session, "--db", self.db, "--space", "nope")
        self.assertEqual(r.returncode, 2)
        self.assertIn("nope", r.stderr)
        r = self.odori("bots", "--session", session, "--space", "nope")
        self.assertEqual(r.returncode, 2)
        self.assertIn("needs --db", r.stderr)

    def test_a_machine_evaluator_learns_from_the_bots_and_replays_the_same(self):
        session = self.new_session(machine={"threshold": 0.6, "min_share": 0.2}, generations=3)
        self.call("session.control", {"session": session, "action": "start"})
        r = self.odori("bots", "--session", session, "--count", "3", "--seed", "6")
        self.assertEqual(r.returncode, 0, r.stderr)
        got = self.call("session.get", {"session": session})[1]["result"]
        self.assertEqual(got["phase"], "finished")
        machine = got["machine"]
        self.assertEqual([m["generation"] for m in machine["generations"]], [0, 1, 2])
        first = machine["generations"][0]
        # Nothing to learn from before the first generation: people see all of it.
        self.assertEqual((first["trusted"], first["human"], first["machine"]), (False, 5, 0))
        self.assertIsNone(first["agreement"])
        # Measured on the second generation, which it had not learned from.
        self.assertGreater(machine["generations"][1]["held_out"], 0)
        self.assertIsNotNone(machine["generations"][1]["rmse"])
        # Sessions created now: trust judged on fitness, the first bred generation varied
        # (the panel not yet measured on bred candidates), and its records say so.
        self.assertEqual((machine["trust_on"], machine["vary_first"], machine["full_when_trusted"]),
                         ("fitness", True, True))
        self.assertTrue(machine["generations"][1]["varied"])
        self.assertTrue(all("fitness" in m for m in machine["generations"]))
        self.assertEqual(machine["human_ratings"], sum(e["scores"] for e in got["evaluators"]))
        self.assertTrue(all(c["scored_by"] in ("panel", "machine") for c in got["candidates"]))
        # Replay learns again from the journal and routes every generation the same way.
        out = os.path.join(self.tmp.name, "export-" + session)
        r = subprocess.run([ODORI, "replay", "--db", self.db, session, "--export", out],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("every digest matches", r.stdout)
        self.assertIn("machine.json", r.stdout)
        # The machine evaluator is saved with the export: its features, criteria and networks.
        with open(os.path.join(out, "machine.json")) as f:
            saved = json.load(f)
        self.assertEqual(saved["format"], "odori-machine-evaluator")
        self.assertEqual(saved["criteria"], 2)
        self.assertEqual(saved["features"][-3:], ["symmetry", "novelty", "com_margin_cm"])
        members = saved["ensemble"]["members"]
        self.assertEqual(len(members), 5)
        self.assertTrue(all(m["inputs"] == len(saved["features"]) and m["outputs"] == 2
                            for m in members))

    def test_bots_score_routines_composed_from_scored_postures(self):
        # A finished posture session leaves its best three postures scored in the space ...
        posture_session = self.new_session()
        self.call("session.control", {"session": posture_session, "action": "start"})
        self.assertEqual(self.odori("bots", "--session", posture_session, "--count", "3",
                                    "--seed", "7").returncode, 0)
        space = self.call("space.list")[1]["result"]["spaces"][0]
        before = {r["routine"] for r in space["routines"]}
        # ... which a routine session composes routines of, from the base posture, by Softmax
        # over Sarsa values the bots' scores feed.
        code, reply, err = self.call("session.create", {
            "space": space["space"], "population": 4, "generations": 3, "seed": 5,
            "routines": {"length": 4, "warmup": 20, "step": 0.8}})
        self.assertEqual(code, 0, err)
        session = reply["result"]["session"]
        self.assertEqual(reply["result"]["views"], ["motion"])
        self.assertEqual(reply["result"]["routines"]["length"], 4)
        self.call("session.control", {"session": session, "action": "start"})
        got = self.call("session.get", {"session": session})[1]["result"]
        self.assertEqual(len(got["candidates"]), 4)
        for c in got["candidates"]:
            self.assertEqual(len(c["postures"]), 4)
            self.assertTrue(c["image"].endswith(".webp"), c["image"])
        r = self.odori("bots", "--session", session, "--count", "3", "--seed", "8")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(json.loads(r.stdout)["scores"], 3 * 4 * 3)
        got = self.call("session.get", {"session": session})[1]["result"]
        self.assertEqual(got["phase"], "finished")
        # The best routine joins the space's routines (DC), 0.8 s a step.
        space = self.call("space.list")[1]["result"]["spaces"][0]
        added = [r for r in space["routines"] if r["routine"] not in before]
        self.assertEqual(len(added), 1)
        self.assertEqual(added[0]["routine"], f"{session} {got['best'][-1]['candidate']}")
        self.assertEqual(added[0]["steps"], 4)
        self.assertAlmostEqual(added[0]["seconds"], 3.2)
        out = os.path.join(self.tmp.name, "export-" + session)
        r = subprocess.run([ODORI, "replay", "--db", self.db, session, "--export", out,
                            "--render", "--workers", "1"],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("every digest matches", r.stdout)
        # Each generation's sheet: a routine a row, posture by posture (4 x 320 px, 4 px gaps
        # between and around them).
        with open(os.path.join(out, "generation-0.png"), "rb") as f:
            png = f.read()
        self.assertEqual(png[:4], b"\x89PNG")
        self.assertEqual(int.from_bytes(png[16:20], "big"), 4 * 320 + 5 * 4)
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        self.assertEqual(len(report["generations"]), 3)
        self.assertTrue(all(len(c["postures"]) == 4 for g in report["generations"]
                            for c in g["candidates"]))
        self.assertEqual(report["new_elements"], [])

    def test_a_routine_session_without_scored_postures_or_with_bad_settings_is_named(self):
        code, reply, _ = self.call("session.create", {
            "space": "x", "population": 4, "generations": 2, "seed": 1,
            "routines": {"length": 1}})
        self.assertEqual((code, reply["code"], reply["field"]), (3, "bad_request", "routines.length"))
        code, reply, _ = self.call("session.create", {
            "space": "x", "population": 4, "generations": 2, "seed": 1})
        self.assertEqual((code, reply["code"], reply["field"]), (3, "bad_request", "limbs"))

    def test_bad_machine_settings_are_named(self):
        code, reply, _ = self.call("session.create", {
            "space": "x", "limbs": ["L1"], "population": 5, "generations": 2, "seed": 1,
            "machine": {"threshold": 2}})
        self.assertEqual((code, reply["code"], reply["field"]), (3, "bad_request", "machine.threshold"))

    def test_bots_are_deterministic_by_seed(self):
        finals = []
        for _ in range(2):
            session = self.new_session()
            self.call("session.control", {"session": session, "action": "start"})
            self.assertEqual(self.odori("bots", "--session", session, "--count", "3", "--seed", "9").returncode, 0)
            got = self.call("session.get", {"session": session})[1]["result"]
            finals.append([(b["candidate"], b["fitness"]) for b in got["best"]])
        self.assertEqual(finals[0], finals[1])

    def test_bots_need_a_session(self):
        r = self.odori("bots", "--count", "2")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--session", r.stderr)
        r = self.odori("bots", "--session", "s999", "--count", "2")
        self.assertEqual(r.returncode, 1)
        self.assertIn("not_found", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
