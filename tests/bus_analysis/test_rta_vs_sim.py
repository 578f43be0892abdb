#!/usr/bin/python3
"""The response-time analysis (tools/bus_analysis/can_rta.py) against an independent reference:
the discrete-event simulation of CAN arbitration in can_bus_sim.py, at the critical instant.

For every message of every set: the analysed busy period t_m, the number of instances Q_m, every
instance's response R_m(q) and the maximum R_m equal the simulated ones exactly (integer bit times).
"""
import random
import sys
import unittest
from fractions import Fraction
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent.parent / "tools" / "bus_analysis"))

import can_bus_sim  # noqa: E402
import can_rta  # noqa: E402

SETS = 450
SEED = 20070130


def worst_case_bits(data_bytes):
    # Stated here rather than taken from can_rta: 11-bit ID frame, worst-case stuffing (docs/design.md §5).
    return 55 + 10 * data_bytes


def random_set(rng, target_u, with_jitter):
    n = rng.randint(2, 10)
    keys = rng.sample(range(0x800), n)
    weights = [rng.random() + 0.05 for _ in range(n)]
    total = sum(weights)
    streams = []
    for key, w in zip(keys, weights):
        c = worst_case_bits(rng.randint(0, 8))
        t = max(c + 1, round(c * total / (w * target_u)))
        j = rng.randint(0, t) if with_jitter and rng.random() < 0.7 else 0
        streams.append({"key": key, "c": c, "t": t, "j": j})
    return streams


def as_streams(spec):
    return [can_rta.Stream(f"M{s['key']:03X}", s["key"], s["c"], s["t"], s["j"]) for s in spec]


class AnalysisEqualsSimulation(unittest.TestCase):
    def check_set(self, spec, stats):
        results = {r.name: r for r in can_rta.analyse(as_streams(spec))}
        for s in spec:
            r = results[f"M{s['key']:03X}"]
            sim_r, sim_end = can_bus_sim.critical_instant_responses(spec, s["key"])
            label = f"set {spec}, message 0x{s['key']:03X}"
            if not r.converged:
                self.assertGreaterEqual(r.hep_utilisation, 1, label)
                stats["unbounded"] += 1
                continue
            self.assertIsNotNone(sim_end, label + ": simulation found no end of the busy period")
            self.assertEqual(r.busy_period, sim_end, label + ": busy period")
            self.assertEqual(r.instances, len(sim_r), label + ": instances Q_m")
            self.assertEqual(r.per_instance, sim_r, label + ": R_m(q)")
            self.assertEqual(r.response, max(sim_r), label + ": R_m")
            stats["messages"] += 1
            stats["max_q"] = max(stats["max_q"], r.instances)
            if r.worst_instance > 0:
                # The case Davis et al. 2007 found: q = 0 alone (the original 1994 analysis) is optimistic.
                self.assertGreater(r.response, r.per_instance[0])
                stats["later_instance_worst"] += 1

    def test_random_sets_match_simulation(self):
        rng = random.Random(SEED)
        stats = {"messages": 0, "later_instance_worst": 0, "max_q": 0, "unbounded": 0}
        for i in range(SETS):
            # A third near saturation (where later instances decide), the rest spread out.
            target = rng.uniform(0.92, 0.999) if i % 3 == 0 else rng.uniform(0.2, 0.85)
            self.check_set(random_set(rng, target, with_jitter=(i % 4 == 3)), stats)
        print(f"{SETS} random sets, {stats['messages']} messages: analysis == simulation; "
              f"{stats['later_instance_worst']} messages with their worst case at q > 0 "
              f"(max Q_m = {stats['max_q']}), {stats['unbounded']} unbounded")
        self.assertGreaterEqual(stats["later_instance_worst"], 20,
                                "the random sets must exercise the q > 0 case")
        self.assertGreaterEqual(stats["max_q"], 3)

    def test_overloaded_sets_are_flagged_not_looped(self):
        rng = random.Random(SEED + 1)
        for _ in range(20):
            spec = random_set(rng, rng.uniform(1.05, 1.5), with_jitter=False)
            results = can_rta.analyse(as_streams(spec))
            lowest = results[-1]
            self.assertFalse(lowest.converged)
            self.assertIsNone(lowest.response)
            self.assertFalse(lowest.meets_deadline)
            # The simulated bus never drains either.
            _, end = can_bus_sim.critical_instant_responses(spec, max(s["key"] for s in spec), max_frames=5000)
            self.assertIsNone(end)


class WorkedExamples(unittest.TestCase):
    def test_davis_2007_three_message_example(self):
        """Modelled on the example of Davis et al. 2007 §3: 125 kbit/s, three 1 ms (125-bit) frames,
        A: T = 2.5 ms, B and C: T = 3.5 ms, deadlines 2.5, 3.25, 3.25 ms (tau = 8 us = 1 bit).
        Periods are not whole bits (312.5, 437.5), hence Fractions. By hand, in bit times:
          A: B = 125, w = 125, R = 250 (2 ms).
          B: B = 125, w = 125 + ceil((w+1)/312.5) 125 = 250, R = 375 (3 ms).
          C: B = 0. Busy period t = ceil(t/312.5) 125 + ceil(t/437.5) 250:
             125 -> 375 -> 500 -> 750 -> 875 -> 875, so t_C = 875, Q_C = ceil(875/437.5) = 2.
             q = 0: w = ceil((w+1)/312.5) 125 + ceil((w+1)/437.5) 125 = 250, R(0) = 375 (3 ms: what
                    the original analysis reports, within the 3.25 ms deadline).
             q = 1: w = 125 + ...: 375 -> 500 -> 625 -> 750 -> 750, R(1) = 750 - 437.5 + 125 = 437.5
                    (3.5 ms): the deadline of 3.25 ms is missed by the second instance.
        """
        h = Fraction(1, 2)
        streams = [can_rta.Stream("A", 1, 125, 312 + h, 0, 312 + h),
                   can_rta.Stream("B", 2, 125, 437 + h, 0, Fraction(40625, 100)),
                   can_rta.Stream("C", 3, 125, 437 + h, 0, Fraction(40625, 100))]
        a, b, c = can_rta.analyse(streams)
        self.assertEqual((a.blocking, a.response), (125, 250))
        self.assertEqual((b.blocking, b.response), (125, 375))
        self.assertEqual((c.blocking, c.busy_period, c.instances), (0, 875, 2))
        self.assertEqual(c.queuing, [250, 750])
        self.assertEqual(c.per_instance, [375, Fraction(875, 2)])
        self.assertEqual(c.worst_instance, 1)
        self.assertTrue(a.meets_deadline and b.meets_deadline)
        self.assertFalse(c.meets_deadline)
        # And the simulation, with the same fractional times, sees the same.
        spec = [{"key": s.priority_key, "c": s.c, "t": s.t, "j": s.j} for s in streams]
        self.assertEqual(can_bus_sim.critical_instant_responses(spec, 3), ([375, Fraction(875, 2)], 875))

    def test_hand_computed_set_with_jitter_and_blocking(self):
        """X: ID 0x10, C 60, T 300, J 20; Y: 0x20, C 100, T 400; Z: 0x30, C 80, T 500 (bit times).
          X: B = max(100, 80) = 100; busy t = 100 + ceil((t+20)/300) 60: 60 -> 160 -> 160, Q = 1;
             w = 100, R = J + w + C = 20 + 100 + 60 = 180.
          Y: B = 80; busy t = 80 + ceil((t+20)/300) 60 + ceil(t/400) 100: 100 -> 240 -> 240, Q = 1;
             w = 80 + ceil((w+21)/300) 60: 80 -> 140 -> 140, R = 240.
          Z: B = 0; busy 80 -> 240 -> 240, Q = 1; w = ceil((w+21)/300) 60 + ceil((w+1)/400) 100:
             0 -> 160 -> 160, R = 240.
        """
        x, y, z = can_rta.analyse([can_rta.Stream("X", 0x10, 60, 300, 20), can_rta.Stream("Y", 0x20, 100, 400),
                                   can_rta.Stream("Z", 0x30, 80, 500)])
        self.assertEqual((x.blocking, x.busy_period, x.instances, x.response), (100, 160, 1, 180))
        self.assertEqual((y.blocking, y.busy_period, y.instances, y.response), (80, 240, 1, 240))
        self.assertEqual((z.blocking, z.busy_period, z.instances, z.response), (0, 240, 1, 240))

    def test_frame_time_is_55_plus_10_s(self):
        self.assertEqual([can_rta.frame_bits(s) for s in range(9)], [55 + 10 * s for s in range(9)])
        with self.assertRaises(ValueError):
            can_rta.frame_bits(9)

    def test_bit_time_rounding_is_conservative(self):
        # 2.5 ms at 125 kbit/s = 312.5 bits: period down, 3 us jitter at 500 kbit/s = 1.5 bits: up.
        self.assertEqual(can_rta.bit_times(Fraction(5, 2), 125_000, 3, Fraction(1)), (312, 0 + 1, 312))
        self.assertEqual(can_rta.bit_times(100, 500_000, 3, Fraction(1, 2)), (50_000, 2, 25_000))


if __name__ == "__main__":
    unittest.main(verbosity=2)
