#!/usr/bin/python3
"""tools/pyfleet without a bus: the CRC against its catalogue check value, the packing against
canmatrix's own decode for every message of the DBC, the E2E checks and their counters,
values refused before sending, the Python UGV's control law in closed loop, and an
unreachable bus (clear message, exit 3)."""
import math
import random
import subprocess
import sys
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools" / "pyfleet"))
import fleet_bus  # noqa: E402
from ugv_node import PLANNER_DEFAULTS, UgvController  # noqa: E402

import canmatrix  # noqa: E402


class FakeBus:
    """Records what FleetBus.send would put on the wire."""

    def __init__(self):
        self.sent = []

    def send(self, msg):
        self.sent.append((msg.arbitration_id, bytes(msg.data)))

    def shutdown(self):
        pass


def fleet_bus_on(fake):
    fb = fleet_bus.FleetBus(bus=fake, messages=MESSAGES, iface="fake0")
    for m in MESSAGES.values():
        fb._by_family[(m.family, m.instance)] = m
    return fb


MESSAGES = fleet_bus.load_dbc(cache=False)


class LayoutCache(unittest.TestCase):
    def test_cached_layout_equals_canmatrix_reading(self):
        import os, tempfile
        with tempfile.TemporaryDirectory() as d:
            os.environ["XDG_CACHE_HOME"] = d
            first = fleet_bus.load_dbc()   # reads with canmatrix, writes the cache
            self.assertEqual(len(list(Path(d, "pyfleet").glob("dbc-*.json"))), 1)
            second = fleet_bus.load_dbc()  # from the cache
            del os.environ["XDG_CACHE_HOME"]
        self.assertEqual(first, MESSAGES)
        self.assertEqual(second, MESSAGES)


class Crc(unittest.TestCase):
    def test_catalogue_check_value(self):
        self.assertEqual(fleet_bus.crc8_sae_j1850(b"123456789"), 0x4B)

    def test_data_id_is_in_the_crc(self):
        data = bytes([0, 0x21, 0x10, 0x27, 0, 0, 7])
        self.assertNotEqual(fleet_bus.crc8_e2e(0xA1, data), fleet_bus.crc8_e2e(0xA2, data))


class PackingAgainstCanmatrix(unittest.TestCase):
    def test_every_message_round_trips_and_matches_canmatrix(self):
        import io, contextlib
        with contextlib.redirect_stdout(io.StringIO()):
            db = canmatrix.formats.loadp_flat(str(fleet_bus.DEFAULT_DBC))
        rng = random.Random(7)
        checked = 0
        for can_id, m in sorted(MESSAGES.items()):
            frame = db.frame_by_id(canmatrix.ArbitrationId(can_id))
            for trial in range(20):
                values = {}
                for s in m.signals:
                    if trial == 0:
                        v = s.minimum
                    elif trial == 1:
                        v = s.maximum
                    else:
                        v = rng.uniform(s.minimum, s.maximum)
                    values[s.name] = v
                data = m.encode(values)
                ours = m.decode(data)
                theirs = {k: float(v.phys_value) for k, v in frame.decode(bytearray(data)).items()}
                for s in m.signals:
                    self.assertAlmostEqual(ours[s.name], theirs[s.name], delta=1e-9, msg=f"{m.name}.{s.name}")
                    self.assertLessEqual(abs(ours[s.name] - values[s.name]), abs(s.factor) / 2 + 1e-9,
                                         msg=f"{m.name}.{s.name}: {values[s.name]} -> {ours[s.name]}")
                checked += 1
        self.assertGreater(len(MESSAGES), 300)
        print(f"packing: {checked} frames of {len(MESSAGES)} messages equal to canmatrix's decode")


class E2e(unittest.TestCase):
    def setUp(self):
        self.fake = FakeBus()
        self.tx = fleet_bus_on(self.fake)
        self.rx = fleet_bus_on(FakeBus())

    def send_setpoint(self, tick):
        self.tx.send("UGV_Setpoint", 1, VelX=0.25, VelY=-1.5, TickEcho=tick)
        return self.fake.sent[-1]

    def test_sent_frames_are_accepted_in_order(self):
        for k in range(40):  # more than one wrap of the counter
            can_id, data = self.send_setpoint(k)
            self.assertEqual(can_id, 0xA1)
            self.assertEqual(data[1] & 0x0F, k % 16)
            f = self.rx.check(can_id, data)
            self.assertIsNotNone(f)
            self.assertEqual((f.family, f.instance, f.signals["TickEcho"]), ("UGV_Setpoint", 1, k))
            self.assertAlmostEqual(f.signals["VelY"], -1.5, delta=1e-9)
        self.assertEqual(sum(self.rx.rejects.values()), 0)

    def test_corrupted_repeated_skipped_and_foreign_frames_are_counted(self):
        can_id, data = self.send_setpoint(0)
        self.assertIsNotNone(self.rx.check(can_id, data))
        self.assertIsNone(self.rx.check(can_id, data))                     # replayed
        bad = bytearray(self.send_setpoint(1)[1])
        bad[3] ^= 0x04
        self.assertIsNone(self.rx.check(can_id, bytes(bad)))               # one bit flipped
        self.send_setpoint(2)
        self.assertIsNone(self.rx.check(can_id, self.send_setpoint(3)[1]))  # 1 and 2 never arrived
        self.assertIsNotNone(self.rx.check(can_id, self.send_setpoint(4)[1]))  # re-synchronised
        self.assertIsNone(self.rx.check(0xA2, data))                       # under another UGV's ID
        self.assertIsNone(self.rx.check(can_id, data[:-1]))                # short
        self.assertIsNone(self.rx.check(0x7FF, data))                      # not in the DBC
        self.assertEqual(dict(self.rx.rejects), {"repeated": 1, "crc": 2, "skipped": 1, "dlc": 1, "unknown_id": 1})

    def test_values_outside_the_dbc_range_are_rejected_before_the_counter(self):
        m = self.tx.layout("SIM_Sync", 0)
        data = bytearray(m.encode({"Tick": 5, "TickPeriod": 100, "Phase": 2, "AliveCounter": 0}))
        data[6] |= 0xC0  # Phase (bits 54..55) = 3, a value the DBC does not have
        data[0] = fleet_bus.crc8_e2e(m.can_id, data)
        self.assertIsNone(self.rx.check(m.can_id, bytes(data)))
        self.assertEqual(dict(self.rx.rejects), {"out_of_range": 1})
        good = bytearray(m.encode({"Tick": 5, "TickPeriod": 100, "Phase": 1, "AliveCounter": 0}))
        good[0] = fleet_bus.crc8_e2e(m.can_id, good)
        self.assertIsNotNone(self.rx.check(m.can_id, bytes(good)))  # counter 0 still unused

    def test_nan_and_out_of_range_are_never_sent(self):
        for bad in (math.nan, math.inf, 20.5, -25.0):
            with self.assertRaises(ValueError):
                self.tx.send("UGV_Setpoint", 0, VelX=bad, VelY=0.0, TickEcho=0)
        with self.assertRaises(ValueError):
            self.tx.send("UGV_Setpoint", 0, NoSuchSignal=1.0)
        self.assertEqual(self.fake.sent, [])
        # The refused frames used no alive counter: the first real one carries 0.
        self.tx.send("UGV_Setpoint", 0, VelX=0.0, VelY=0.0, TickEcho=0)
        self.assertEqual(self.fake.sent[0][1][1] & 0x0F, 0)


class PythonUgvLaw(unittest.TestCase):
    """The example node's law in closed loop with an integrator of its own."""

    def run_to(self, target, obstacles, steps=900):
        p = dict(PLANNER_DEFAULTS, max_speed_mps=3.0, max_accel_mps2=3.0)
        c = UgvController(p, 0.15, 0.1)
        x, y = 80.0, 0.0
        worst = math.inf
        speed = 0.0
        for _ in range(steps):
            ux, uy = c.step(x, y, target[0], target[1], obstacles)
            speed = max(speed, abs(ux), abs(uy))
            x, y = x + ux * 0.1, y + uy * 0.1
            for ox, oy, r, _, _ in obstacles:
                worst = min(worst, math.hypot(x - ox, y - oy) - r)
        return math.hypot(x - target[0], y - target[1]), worst, speed

    def test_reaches_its_target_within_epsilon_inside_the_velocity_box(self):
        dist, _, speed = self.run_to((25.0, 25.0), [])
        self.assertLess(dist, 0.15)
        self.assertLessEqual(speed, 3.0 + 1e-9)

    def test_obstacle_on_the_straight_line_is_kept_clear(self):
        # Obstacle on the segment base -> target, off-centre so the barrier can slide round it.
        dist, clearance, _ = self.run_to((40.0, 30.0), [(60.0, 15.2, 5.0, 0.0, 0.0)], steps=1500)
        self.assertGreaterEqual(clearance, 0.0)
        self.assertLess(dist, 0.15)


class PythonUgvNodeSync(unittest.TestCase):
    """The node steps only on fresh SYNCs (as firmware/nodes/sync_gate.hpp) and answers each."""

    def test_replayed_far_ahead_and_early_end_syncs_are_ignored(self):
        from ugv_node import UgvNode
        fake = FakeBus()
        node = UgvNode(fleet_bus_on(fake), {"ugvs": 6, "t_f_s": 110, "tick_period_ms": 100}, 1)
        forged = [(0, 0), (1, 0), (1, 0), (0, 0), (60, 0), (2, 0), (3, 2)]
        mission = [(k, 0 if k < 600 else 1) for k in range(3, 1101)] + [(1101, 2)]
        for tick, phase in forged + mission:
            node.on_sync(tick, phase)
        self.assertEqual(node.ignored_syncs, 4)  # 1 again, 0, 60 (a jump of 59), an early end
        self.assertEqual(node.steps, 1102)       # every tick of the mission once
        self.assertTrue(node.ended)
        echoes = [d[5] >> 4 | (d[6] & 0x0F) << 4 for i, d in fake.sent if i == 0xA1]  # TickEcho, bits 44..51
        self.assertEqual(echoes, [k & 0xFF for k in range(1101)])  # one setpoint per tick, none at the end


class UnreachableBus(unittest.TestCase):
    def test_watcher_and_node_say_why_and_exit_3(self):
        for cmd in ([str(ROOT / "tools/pyfleet/watch_fleet.py"), "--iface", "pyfleetnone0"],
                    [str(ROOT / "tools/pyfleet/ugv_node.py"), "--scenario",
                     str(ROOT / "sim_host/scenarios/ci_small.json"), "--index", "1", "--iface", "pyfleetnone0"]):
            r = subprocess.run([sys.executable] + cmd, capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 3, r.stderr)
            self.assertIn("CAN bus unreachable", r.stderr)
            self.assertIn("pyfleetnone0", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
