#!/usr/bin/python3
"""tools/bus_analysis/bus_report end to end: a tiny DBC computed by hand, the real fleet.dbc,
the budget exit codes, and every kind of bad input (exit 2, the offending message named)."""
import importlib.util
import json
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
TOOL = REPO / "tools" / "bus_analysis" / "bus_report"
FLEET_DBC = REPO / "can_dbc" / "fleet.dbc"
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(REPO / "tools" / "bus_analysis"))

import can_bus_sim  # noqa: E402
import fleet_population  # noqa: E402

HEADER = '''VERSION ""

NS_ :

BS_:

BU_: ECU_A ECU_B

'''
ATTRIBUTE_DEFS = '''BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;
BA_DEF_ BO_ "GenMsgSendType" ENUM "Cyclic","Event";
BA_DEF_DEF_ "GenMsgCycleTime" 0;
BA_DEF_DEF_ "GenMsgSendType" "Cyclic";
'''


def message(can_id, name, dlc, sender="ECU_A"):
    return f'BO_ {can_id} {name}: {dlc} {sender}\n SG_ Payload : 0|8@1+ (1,0) [0|255] "" ECU_B\n\n'


def cycle(can_id, ms, event=False):
    return f'BA_ "GenMsgCycleTime" BO_ {can_id} {ms};\nBA_ "GenMsgSendType" BO_ {can_id} {1 if event else 0};\n'


# Tiny bus: A 0x100 DLC 8 every 10 ms, B 0x200 DLC 2 every 20 ms, E 0x300 DLC 4 event, >= 50 ms apart.
TINY = (HEADER + message(0x100, "Alpha", 8) + message(0x200, "Bravo", 2) + message(0x300, "Echo", 4)
        + ATTRIBUTE_DEFS + cycle(0x100, 10) + cycle(0x200, 20) + cycle(0x300, 50, event=True))


class ToolRun:
    def __init__(self, args, dbc_text=None):
        with tempfile.TemporaryDirectory() as d:
            self._run(Path(d), args, dbc_text)

    def _run(self, tmp, args, dbc_text):
        if dbc_text is not None:
            (tmp / "in.dbc").write_text(dbc_text)
            args = ["--dbc", str(tmp / "in.dbc")] + args
        self.out = tmp / "out"
        proc = subprocess.run([str(TOOL), "--out", str(self.out)] + args, capture_output=True, text=True)
        self.rc, self.stdout, self.stderr = proc.returncode, proc.stdout, proc.stderr
        js = self.out / "bus_report.json"
        self.report = json.loads(js.read_text()) if js.exists() else None
        md = self.out / "bus_report.md"
        self.markdown = md.read_text() if md.exists() else None

    def bitrate(self, bps):
        return next(b for b in self.report["bitrates"] if b["bitrate_bps"] == bps)

    def row(self, bps, name):
        return next(r for r in self.bitrate(bps)["messages"] if r["name"] == name)


class TinyDbc(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.run_ = ToolRun([], TINY)

    def test_exit_0_and_both_files(self):
        self.assertEqual(self.run_.rc, 0, self.run_.stderr)
        self.assertIsNotNone(self.run_.report)
        self.assertIn("Verdict: PASS", self.run_.markdown)

    def test_utilisation_by_hand(self):
        # C = 55 + 10 s bits: Alpha 135, Bravo 75, Echo 95.
        # 1 Mbit/s: 135/10000 + 75/20000 = 1.725 % cyclic; + 95/50000 = 1.915 % with the event frame.
        one = self.run_.bitrate(1_000_000)
        self.assertAlmostEqual(one["utilisation_cyclic"], 0.01725, places=12)
        self.assertAlmostEqual(one["utilisation_total"], 0.01915, places=12)
        # 500 kbit/s: every frame takes twice as long.
        half = self.run_.bitrate(500_000)
        self.assertAlmostEqual(half["utilisation_cyclic"], 0.0345, places=12)
        self.assertAlmostEqual(half["utilisation_total"], 0.0383, places=12)
        self.assertIn("| cyclic frames only | 1.73 % |", self.run_.markdown)

    def test_response_times_by_hand(self):
        # 1 Mbit/s, us = bits. Alpha: B = max(75, 95) = 95, R = 95 + 135 = 230.
        # Bravo: B = 95, w = 95 + 135 = 230, R = 305. Echo (lowest): B = 0, w = 135 + 75, R = 305.
        self.assertEqual(self.run_.row(1_000_000, "Alpha")["r_us"], 230)
        self.assertEqual(self.run_.row(1_000_000, "Bravo")["r_us"], 305)
        self.assertEqual(self.run_.row(1_000_000, "Echo")["r_us"], 305)
        self.assertEqual(self.run_.row(500_000, "Echo")["r_us"], 610)
        self.assertEqual(self.run_.row(1_000_000, "Alpha")["slack_us"], 10_000 - 230)
        self.assertEqual(self.run_.row(1_000_000, "Echo")["type"], "Event")
        worst = self.run_.bitrate(1_000_000)["worst_ratio"]
        self.assertEqual(worst["name"], "Alpha")          # 230 / 10000 > 305 / 20000 > 305 / 50000
        self.assertAlmostEqual(worst["ratio"], 230 / 10_000)

    def test_table_sorted_by_id(self):
        rows = re.findall(r"^\| (0x[0-9A-F]{3}) \| (\w+) \|", self.run_.markdown, re.M)
        self.assertEqual(rows[:3], [("0x100", "Alpha"), ("0x200", "Bravo"), ("0x300", "Echo")])

    def test_utilisation_over_limit_exits_1(self):
        r = ToolRun(["--max-utilisation", "0.019"], TINY)
        self.assertEqual(r.rc, 1)
        self.assertIn("exceeds the limit", r.stdout)
        self.assertEqual(ToolRun(["--max-utilisation", "0.0192"], TINY).rc, 0)

    def test_deadline_miss_exits_1_and_is_flagged(self):
        # Deadline 0.02 x 10 ms = 200 us < R_Alpha = 230 us (Bravo: 400 us > 305 us, Echo 1000 us).
        r = ToolRun(["--deadline-factor", "0.02", "--bitrate", "1000000"], TINY)
        self.assertEqual(r.rc, 1)
        self.assertEqual(r.row(1_000_000, "Alpha")["flag"], "MISS")
        self.assertEqual(r.row(1_000_000, "Bravo")["flag"], "")
        self.assertEqual(r.bitrate(1_000_000)["missed"], ["Alpha"])
        self.assertIn("| MISS |", r.markdown)

    def test_jitter_adds_to_response(self):
        # J_Alpha = 50 us: R_Alpha = 50 + 95 + 135 = 280; Bravo sees Alpha's jitter: unchanged here.
        r = ToolRun(["--jitter-us", "Alpha=50", "--bitrate", "1000000"], TINY)
        self.assertEqual(r.rc, 0, r.stderr)
        self.assertEqual(r.row(1_000_000, "Alpha")["r_us"], 280)

    def test_overloaded_bus_is_reported_not_looped(self):
        overload = (HEADER + message(0x100, "Alpha", 8) + message(0x200, "Bravo", 8) + ATTRIBUTE_DEFS
                    + cycle(0x100, 1) + cycle(0x200, 1))   # 2 x 135 us every 1 ms at 250 kbit/s: 108 %
        r = ToolRun(["--bitrate", "250000", "--max-utilisation", "1"], overload)
        self.assertEqual(r.rc, 1)
        self.assertEqual(r.row(250_000, "Bravo")["flag"], "UNBOUNDED")
        self.assertEqual(r.row(1_000_000, "Bravo")["flag"], "")
        self.assertIn("do not converge", r.markdown)


class FleetDbc(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.run_ = ToolRun(["--dbc", str(FLEET_DBC)])

    def test_runs_within_budget(self):
        self.assertEqual(self.run_.rc, 0, self.run_.stdout + self.run_.stderr)
        one = self.run_.bitrate(1_000_000)
        print(f"\nfleet.dbc, 20 UAVs + 20 UGVs, 1 Mbit/s: utilisation cyclic {100 * one['utilisation_cyclic']:.2f} %, "
              f"cyclic + event worst case {100 * one['utilisation_total']:.2f} %; longest R "
              f"{one['worst_response']['r_us']:g} us ({one['worst_response']['name']})")
        self.assertLessEqual(one["utilisation_total"], 0.35)
        self.assertEqual(one["missed"] + one["unbounded"], [])

    def test_every_message_listed_once(self):
        # SecOC authenticators (*_Auth*) are on the bus only with --secoc (class SecOcOn).
        names = [n for n in re.findall(rb"^BO_ \d+ (\w+):", FLEET_DBC.read_bytes(), re.M) if b"_Auth" not in n]
        # Every message of the DBC, but the per-formula IDs beyond the default spec's 8 formulas.
        off_bus = set(self.run_.report["not_on_bus"])
        self.assertEqual(sorted(off_bus), sorted(f"MON_{fam}_{k:02d}" for fam in ("Robustness", "Members")
                                                 for k in range(8, 12)))
        expected = sorted(n.decode() for n in names if n.decode() not in off_bus)
        for b in self.run_.report["bitrates"]:
            listed = [r["name"] for r in b["messages"]]
            self.assertEqual(sorted(listed), expected)
            self.assertEqual(len(set(listed)), len(listed))
            self.assertEqual([r["id"] for r in b["messages"]], sorted(r["id"] for r in b["messages"]))
        md_rows = re.findall(r"^\| 0x[0-9A-F]{3} \| (\w+) \|", self.run_.markdown, re.M)
        self.assertEqual(len(md_rows), 2 * len(expected))      # one table per bit rate

    def test_fleet_matches_simulation(self):
        # The analysis of the real fleet against the independent simulation, message by message.
        rows = self.run_.bitrate(1_000_000)["messages"]
        spec = [{"key": r["id"], "c": r["c_bits"], "t": r["t_bits"], "j": r["j_bits"]} for r in rows]
        for r in rows:
            responses, _ = can_bus_sim.critical_instant_responses(spec, r["id"])
            self.assertEqual(r["r_bits"], max(responses), r["name"])

    def test_smaller_fleet_sends_fewer_instances(self):
        r = ToolRun(["--dbc", str(FLEET_DBC), "--scenario", str(REPO / "sim_host/scenarios/ci_small.json"),
                     "--bitrate", "1000000"])
        self.assertEqual(r.rc, 0, r.stderr)
        names = [m["name"] for m in r.bitrate(1_000_000)["messages"]]
        # 11 per-UAV and 5 per-UGV families for 6 + 6 vehicles, 2 per-formula families for the
        # 8 formulas of specs/phi.sastl, plus 4 single frames.
        self.assertEqual(len(names), 11 * 6 + 5 * 6 + 2 * 8 + 4)
        self.assertIn("UAV_Setpoint_05", names)
        self.assertNotIn("UAV_Setpoint_06", names)
        self.assertIn("UAV_Setpoint_06", r.report["not_on_bus"])

    def test_defaults_match_the_default_scenario(self):
        scenario = json.loads((REPO / "sim_host/scenarios/paper_default.json").read_text())
        formulas = len(re.findall(r"^formula ", (REPO / "specs/phi.sastl").read_text(), re.M))
        expected = {"uavs": scenario["uavs"], "ugvs": scenario["ugvs"], "formulas": formulas}
        self.assertEqual(fleet_population.DEFAULT_POPULATION, expected)
        self.assertEqual(self.run_.report["settings"]["population"], expected)

    def test_population_table_matches_the_plan(self):
        # Ask the plan itself: with distinct fleet sizes, each family's instance count tells its population.
        spec = importlib.util.spec_from_file_location("fleet_frames_probe", REPO / "tools/dbc/fleet_frames.py")
        plan = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(plan)
        plan.FLEET_UAVS, plan.FLEET_UGVS, plan.MAX_FORMULAS = 7, 9, 11
        derived = {}
        for fam in plan.families():
            if fam.secoc_auth_of:
                continue  # an authenticator family takes the population of the family it follows
            if fam.instances == 7:
                derived[fam.name] = "uavs"
            elif fam.instances == 9:
                derived[fam.name] = "ugvs"
            elif fam.instances == 11:
                derived[fam.name] = "formulas"
            else:
                self.assertEqual(fam.instances, 1, fam.name)
        self.assertEqual(fleet_population.POPULATION_OF_FAMILY, derived)


class SecOcOn(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.off = ToolRun(["--dbc", str(FLEET_DBC), "--bitrate", "1000000"])
        cls.on = ToolRun(["--dbc", str(FLEET_DBC), "--bitrate", "1000000", "--secoc"])

    def test_every_protected_message_gets_its_authenticator_and_nothing_else(self):
        off = {r["name"]: r for r in self.off.bitrate(1_000_000)["messages"]}
        on = {r["name"]: r for r in self.on.bitrate(1_000_000)["messages"]}
        auth = sorted(n for n in on if n not in off)
        self.assertEqual(set(off) - set(on), set())
        protected = ("SIM_Sync", "UAV_Setpoint", "UGV_Setpoint", "UAV_State", "UGV_State", "UAV_Handoff",
                     "MON_Advice", "MON_Target", "MON_Robustness", "MON_Verdict", "MON_Members")
        expected = sorted(n.replace(fam, fam + "_Auth", 1) for n in off for fam in protected
                          if n == fam or re.fullmatch(re.escape(fam) + r"_\d\d", n))
        self.assertEqual(auth, expected)
        for a in auth:
            base = a.replace("_Auth", "")
            self.assertEqual(on[a]["id"], off[base]["id"] + 0x480, a)
        self.assertEqual(self.on.report["secoc_off"]["authenticators_on_bus"], len(auth))

    def test_load_with_secoc_on_is_reported_beside_todays(self):
        one_off, one_on = self.off.bitrate(1_000_000), self.on.bitrate(1_000_000)
        off = self.on.report["secoc_off"]
        self.assertAlmostEqual(off["utilisation_total"], one_off["utilisation_total"], places=12)
        self.assertAlmostEqual(off["utilisation_cyclic"], one_off["utilisation_cyclic"], places=12)
        # Each authenticator adds one 5-byte frame (55 + 50 bit times) per period of its frame.
        added = sum((55 + 10 * 5) / (r["t_bits"]) for r in one_on["messages"] if "_Auth" in r["name"])
        self.assertAlmostEqual(one_on["utilisation_total"] - one_off["utilisation_total"], added, places=9)
        print(f"\nSecOC on, 1 Mbit/s: cyclic {100 * one_on['utilisation_cyclic']:.2f} %, worst case "
              f"{100 * one_on['utilisation_total']:.2f} % (off: {100 * one_off['utilisation_total']:.2f} %)")
        self.assertIn("SecOC on", self.on.stdout)
        self.assertIn("SecOC on", self.on.markdown)

    def test_secoc_mode_is_judged_against_its_own_limit(self):
        # docs/design.md §5.6: 0.35 without SecOC, 0.50 with it; an explicit limit still applies.
        self.assertEqual(self.off.report["settings"]["max_utilisation"], 0.35)
        self.assertEqual(self.on.report["settings"]["max_utilisation"], 0.50)
        one_on = self.on.bitrate(1_000_000)
        self.assertGreater(one_on["utilisation_total"], 0.35)
        self.assertLessEqual(one_on["utilisation_total"], 0.50)
        self.assertEqual(self.on.rc, 0, self.on.stdout)
        strict = ToolRun(["--dbc", str(FLEET_DBC), "--bitrate", "1000000", "--secoc", "--max-utilisation", "0.35"])
        self.assertEqual(strict.rc, 1, strict.stdout)

    def test_secoc_mode_is_analysed_at_1_mbit_unless_asked_for_more(self):
        # SecOC mode is specified for 1 Mbit/s only (docs/design.md §5.6); at 500 kbit/s frames
        # miss their deadline, which an explicit --bitrate still shows.
        default = ToolRun(["--dbc", str(FLEET_DBC), "--secoc"])
        self.assertEqual([b["bitrate_bps"] for b in default.report["bitrates"]], [1_000_000])
        self.assertEqual(default.rc, 0, default.stdout)
        both = ToolRun(["--dbc", str(FLEET_DBC), "--secoc", "--bitrate", "1000000,500000"])
        self.assertEqual(both.rc, 1, both.stdout)
        self.assertIn("500 kbit/s", both.stdout)


def bad(body_messages, attributes):
    return HEADER + body_messages + ATTRIBUTE_DEFS + attributes


class BadInputs(unittest.TestCase):
    def assert_bad(self, dbc_text, *needles, args=None):
        r = ToolRun(args or [], dbc_text)
        self.assertEqual(r.rc, 2, r.stdout + r.stderr)
        for needle in needles:
            self.assertIn(needle, r.stderr)
        self.assertIsNone(r.report)
        return r

    def test_missing_dbc(self):
        r = ToolRun(["--dbc", "/nonexistent/dir/nothing.dbc"])
        self.assertEqual(r.rc, 2)
        self.assertIn("nothing.dbc", r.stderr)
        self.assertIn("cannot read", r.stderr)

    def test_unreadable_dbc(self):
        with tempfile.TemporaryDirectory() as d:
            r = ToolRun(["--dbc", d])                # a directory is not a readable file
            self.assertEqual(r.rc, 2)
            self.assertIn("cannot read", r.stderr)

    def test_not_a_dbc(self):
        self.assert_bad("this is not a DBC file\n", "no messages")

    def test_message_without_cycle_time(self):
        self.assert_bad(bad(message(0x100, "Alpha", 8) + message(0x200, "NoCycle", 8), cycle(0x100, 10)),
                        "NoCycle", "GenMsgCycleTime")

    def test_dlc_above_8(self):
        self.assert_bad(bad(message(0x100, "TooLong", 9), cycle(0x100, 10)), "TooLong", "DLC 9")

    def test_duplicate_id(self):
        self.assert_bad(bad(message(0x100, "First", 8) + message(0x100, "Second", 8), cycle(0x100, 10)),
                        "First", "Second", "duplicate ID 0x100")

    def test_extended_id(self):
        ext = 0x80000000 | 0x1234
        self.assert_bad(bad(message(ext, "Extended", 8), cycle(ext, 10)), "Extended", "extended (29-bit)")

    def test_standard_id_above_0x7ff(self):
        self.assert_bad(bad(message(0x100, "Fine", 8) + message(0x900, "TooHigh", 8), cycle(0x100, 10)
                            + cycle(0x900, 10)), "TooHigh", "0x900")

    def test_unknown_send_type(self):
        text = bad(message(0x100, "Odd", 8), cycle(0x100, 10)).replace('"Cyclic","Event"', '"Cyclic","Event","IfActive"')
        text = text.replace('BA_ "GenMsgSendType" BO_ 256 0;', 'BA_ "GenMsgSendType" BO_ 256 2;')
        self.assert_bad(text, "Odd", "IfActive")

    def test_family_without_population(self):
        fam = ('BA_DEF_ BO_ "FleetFamily" STRING ;\nBA_DEF_ BO_ "FleetInstance" INT 0 31;\n'
               'BA_ "FleetFamily" BO_ 256 "Widget";\nBA_ "FleetInstance" BO_ 256 0;\n'
               'BA_ "FleetFamily" BO_ 257 "Widget";\nBA_ "FleetInstance" BO_ 257 1;\n')
        text = bad(message(0x100, "Widget_00", 8) + message(0x101, "Widget_01", 8),
                   cycle(0x100, 10) + cycle(0x101, 10) + fam)
        self.assert_bad(text, "Widget", "--instances Widget=N")
        ok = ToolRun(["--instances", "Widget=1"], text)
        self.assertEqual(ok.rc, 0, ok.stderr)
        self.assertEqual([m["name"] for m in ok.bitrate(1_000_000)["messages"]], ["Widget_00"])

    def test_fleet_larger_than_the_dbc(self):
        r = ToolRun(["--dbc", str(FLEET_DBC), "--uavs", "40"])
        self.assertEqual(r.rc, 2)
        self.assertIn("UAV_Setpoint", r.stderr)
        self.assertIn("--uavs 40", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
