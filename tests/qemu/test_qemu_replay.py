#!/usr/bin/python3
"""CTest qemu_replay_ci_small / qemu_replay_paper_budgets: tools/qemu_replay/run_replay must find
the QEMU images' outputs equal to the host twin's (and the twin's to the mission's), and write
one icount_<node>.csv row per step in the fleet-icount v1 format. With --paper (paper_default,
40 agents) the step budgets are asserted at every step (run_replay's BUDGETS: UAV 50 000, UGV
5 000, monitor phi1-phi4 50 000, full spec 200 000 instructions): a step over its budget fails."""
import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
IMAGES = ("fleet_uav_qemu.elf", "fleet_ugv_qemu.elf", "fleet_monitor_qemu.elf")
CSVS = {"uav": "fleet_uav_qemu.elf", "ugv": "fleet_ugv_qemu.elf", "monitor": "fleet_monitor_qemu.elf",
        "monitor_phi1_4": "fleet_monitor_qemu.elf"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--target-build", required=True)
    ap.add_argument("--host-build", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--paper", action="store_true", help="paper_default, budgets asserted at every step")
    a = ap.parse_args()
    image_dir = Path(a.target_build) / "targets" / "qemu_mps2"
    missing = [i for i in IMAGES if not (image_dir / i).is_file()]
    if missing:
        print(f"FAIL: QEMU image(s) {', '.join(missing)} missing in {image_dir}. Build the cross build first:\n"
              f"  cmake --preset cortex-m4f && cmake --build --preset cortex-m4f\n"
              f"or point FLEET_TARGET_BUILD_DIR (now {a.target_build}) at a cross build that has them.")
        return 1
    cmd = [sys.executable, str(ROOT / "tools" / "qemu_replay" / "run_replay"), "--target-build", a.target_build,
           "--host-build", a.host_build, "--out", a.out, "--timeout", "120"]
    cmd += ["--paper"] if a.paper else ["--scenario", "ci_small", "--no-budget"]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(p.stdout)
    failures = []
    if p.returncode != 0:
        failures.append(f"run_replay exited {p.returncode} (1: outputs differ or a run failed; 3: a step over its budget)")
    if "run_replay: outputs equal" not in p.stdout:
        failures.append("run_replay did not report equal outputs")
    out = Path(a.out)
    # Every SIM_Sync of the mission is one step.
    log = out / "mission" / "bus.log"
    syncs = sum(1 for line in log.read_text().splitlines() if " 010#" in line) if log.is_file() else 0
    if syncs == 0:
        failures.append("no SIM_Sync in the mission's bus log")
    for node, image in CSVS.items():
        csv = out / f"icount_{node}.csv"
        if not csv.is_file():
            failures.append(f"{csv.name} missing")
            continue
        lines = csv.read_text().splitlines()
        head = ["# fleet-icount v1", f"# role={node.split('_')[0]} image={image} period_ns=100000000",
                "step,instructions"]
        if lines[:3] != head:
            failures.append(f"{csv.name}: header {lines[:3]} != {head}")
        rows = [r.split(",") for r in lines[3:]]
        steps = [int(r[0]) for r in rows]
        if steps != list(range(syncs)):
            failures.append(f"{csv.name}: {len(rows)} rows for {syncs} steps, or steps not 0..{syncs - 1}")
        if any(int(r[1]) <= 0 for r in rows):
            failures.append(f"{csv.name}: a step with no instructions")
    for f in failures:
        print(f"FAIL: {f}")
    print("qemu_replay_paper_budgets:" if a.paper else "qemu_replay_ci_small:", "PASS" if not failures else "FAIL")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
