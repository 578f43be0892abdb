#!/usr/bin/python3
"""tools/layers/check_layers on copies of the tree: the clean copy passes; in a copy with every
injection below, each upward or sideways include and the folder without a rule is reported
with its file:line; rules naming an unknown component are refused."""
import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

# (file to append to, line appended, text the report must contain)
INJECTIONS = [
    ("firmware/coverage/grid.hpp", '#include "nodes/uav_node.hpp"',
     '(firmware/nodes): firmware/coverage may include firmware/core'),
    ("firmware/planner/ugv_planner.hpp", '#include "core/e2e.hpp"',
     '(firmware/core): firmware/planner may include nothing else'),
    ("firmware/core/e2e.hpp", '#include "apps/node_params.hpp"',
     '(sim_host): firmware/core may include'),
    ("firmware/monitor/engine.hpp", '#include "../../sim_host/scenario/spec_text.hpp"',
     '(sim_host): firmware/monitor may include'),
    ("firmware/nodes/uav_node.hpp", '#include "images/image_loop.hpp"',
     '(targets/stm32f446): firmware/nodes may include'),
    ("firmware/nodes/ugv_node.cpp", '#include "../../tools/qemu_replay/file_stream.hpp"',
     '(tools): firmware/nodes may include'),
    ("hal/stm32f446/src/board.cpp", '#include "core/inbox.hpp"',
     '(firmware/core): hal/stm32f446 may include'),
    ("hal/include/hal/can_port.hpp", '#include "hal/linux/posix_clock.hpp"',
     '(hal/linux): hal/include may include nothing else'),
    ("hal/qemu_mps2/include/qemu_mps2/icount_clock.hpp", '#include "replay/byte_stream.hpp"',
     '(targets/qemu_mps2): hal/qemu_mps2 may include'),
    ("sim_host/world/world.cpp", '#include "replay/replay_file.hpp"',
     '(targets/qemu_mps2): sim_host may include'),
    ("firmware/guidance/advice_policy.cpp", '#include <monitor/engine.hpp>',
     '(firmware/monitor): firmware/guidance may include nothing else'),
    ("firmware/coverage/grid.hpp", '#include "coverage/no_such_file.hpp"',
     'resolves to no file of the tree'),
]


def copy_tree(root, dst, rules):
    if dst.exists():
        shutil.rmtree(dst)
    for top in json.loads(rules.read_text())["scan"]:
        shutil.copytree(root / top, dst / top, ignore=shutil.ignore_patterns("__pycache__"))


def run(checker, tree, rules):
    p = subprocess.run([sys.executable, str(checker), "--root", str(tree), "--rules", str(rules)],
                       capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    root, work = Path(a.root), Path(a.work)
    checker = root / "tools/layers/check_layers"
    rules = root / "tools/layers/rules.json"
    failures = []

    tree = work / "tree"
    copy_tree(root, tree, rules)
    code, out = run(checker, tree, rules)
    if code != 0:
        failures.append(f"clean copy: exit {code}, expected 0\n{out}")

    # Every injection into one copy, one run: each must be reported on its own line.
    copy_tree(root, tree, rules)
    for rel, line, _ in INJECTIONS:
        with open(tree / rel, "a") as f:
            f.write("\n" + line + "\n")
    # A folder without a row in the rules is a violation, not silently unchecked.
    (tree / "firmware/newcap").mkdir()
    (tree / "firmware/newcap/x.hpp").write_text('#pragma once\n')
    code, out = run(checker, tree, rules)
    if code != 1:
        failures.append(f"injected copy: exit {code}, expected 1\n{out}")
    lines = out.splitlines()
    for rel, line, expect in INJECTIONS:
        target = line.split(None, 1)[1].strip('"<>')
        if any(l.startswith(rel + ":") and target in l and expect in l for l in lines):
            print(f"caught: {rel} += {line}")
        else:
            failures.append(f"{rel} += {line}: not reported with '{expect}'")
    if any(l.startswith("firmware/newcap/x.hpp: belongs to no component") for l in lines):
        print("caught: firmware/newcap/x.hpp (no component)")
    else:
        failures.append("firmware/newcap/x.hpp (no component) not reported")
    if len([l for l in lines if l.startswith(("firmware/", "hal/", "sim_host/"))]) != len(INJECTIONS) + 1:
        failures.append(f"expected exactly {len(INJECTIONS) + 1} violations\n{out}")

    # Rules that name an unknown component are refused (exit 2).
    bad = json.loads(rules.read_text())
    bad["components"]["firmware/coverage"]["may_include"].append("firmware/cor")
    bad_rules = work / "bad_rules.json"
    bad_rules.write_text(json.dumps(bad))
    code, out = run(checker, tree, bad_rules)
    if code != 2 or "unknown component firmware/cor" not in out:
        failures.append(f"bad rules: exit {code}, expected 2\n{out}")
    else:
        print("caught: rules naming an unknown component")

    shutil.rmtree(tree)
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
