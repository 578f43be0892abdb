"""Writes the bus budget as DIR/bus_report.md (for people) and DIR/bus_report.json (for tools)."""
import json
from pathlib import Path


def _num(x, digits=1):
    if x is None:
        return "—"
    if float(x).is_integer():
        return f"{int(x)}"
    return f"{x:.{digits}f}"


def _pct(u):
    return f"{100 * u:.2f} %"


def _rate(bps):
    return f"{bps / 1e6:g} Mbit/s" if bps >= 1_000_000 else f"{bps / 1000:g} kbit/s"


def markdown(report):
    s = report["settings"]
    out = []
    add = out.append
    add("# CAN bus load and worst-case response times\n")
    pop = ", ".join(f"{v} {k.upper()[:-1]}s" for k, v in s["population"].items())
    add(f"- DBC: `{s['dbc']}`; fleet: {pop}"
        + (f"; instance overrides: {s['family_instances']}" if s["family_instances"] else "")
        + f". {s['messages_on_bus']} of the DBC's {s['messages_in_dbc']} messages are on the bus "
        "(instances beyond the fleet are reserved IDs, never sent).")
    add("- Frame time: C = (55 + 10·s) bit times, s = data bytes (11-bit ID, worst-case bit stuffing, "
        "3-bit interframe space included; docs/design.md §5, Davis et al. 2007 eq. 3).")
    add("- Response times: Davis, Burns, Bril, Lukkien 2007, eq. 12–15: blocking by the longest "
        "lower-priority frame, level-m busy period, every instance q in it. "
        f"Queuing jitter {s['jitter_desc']}; deadline = {s['deadline_factor']} × period.")
    add("- Event frames (GenMsgSendType Event) are counted at their minimum inter-arrival time "
        "(GenMsgCycleTime): an **upper bound** of their load, not their actual rate.")
    add(f"- Budget: every message meets its deadline at every bit rate below, and the cyclic + event "
        f"utilisation at {_rate(s['budget_bitrate_bps'])} is ≤ {_pct(s['max_utilisation'])}.\n")
    off = report.get("secoc_off")
    if off:
        add(f"- SecOC on: {off['authenticators_on_bus']} authenticator frames (firmware/secoc) are on the bus. "
            f"Without them, at {_rate(off['bitrate_bps'])}: cyclic {_pct(off['utilisation_cyclic'])}, "
            f"cyclic + event worst case {_pct(off['utilisation_total'])}.\n")
    v = report["verdict"]
    add(f"**Verdict: {'PASS' if v['ok'] else 'FAIL'}**" + ("" if v["ok"] else " — " + "; ".join(v["reasons"])))
    add("")

    for b in report["bitrates"]:
        add(f"## {_rate(b['bitrate_bps'])} (τ_bit = {_num(b['bit_time_us'], 3)} µs)\n")
        add("| Load | Utilisation |")
        add("|---|---:|")
        add(f"| cyclic frames only | {_pct(b['utilisation_cyclic'])} |")
        add(f"| event frames at their minimum inter-arrival (bound) | {_pct(b['utilisation_event_bound'])} |")
        add(f"| **cyclic + event worst case** | **{_pct(b['utilisation_total'])}** |\n")
        add("| Family | First ID | Type | On bus | DLC | C µs | T ms | Utilisation |")
        add("|---|---|---|---:|---:|---:|---:|---:|")
        for f in b["families"]:
            add(f"| {f['family']} | 0x{f['first_id']:03X} | {f['type']} | {f['instances']} | {f['dlc']} | "
                f"{_num(f['c_us'])} | {f['t_ms']} | {_pct(f['utilisation'])} |")
        add("")
        wr, wt = b["worst_ratio"], b["worst_response"]
        if wr:
            add(f"- Worst R/deadline: **{wr['ratio']:.4f}** ({wr['name']}: R = {_num(wr['r_us'])} µs, "
                f"deadline {_num(wr['deadline_ms'], 3)} ms)")
            add(f"- Longest response time: {_num(wt['r_us'])} µs ({wt['name']}, deadline "
                f"{_num(wt['deadline_ms'], 3)} ms)")
        n = len(b["messages"])
        if b["missed"] or b["unbounded"]:
            line = f"- Verdict at {_rate(b['bitrate_bps'])}: **FAIL** — "
            parts = []
            if b["missed"]:
                parts.append(f"{len(b['missed'])} of {n} messages miss their deadline: {', '.join(b['missed'])}")
            if b["unbounded"]:
                parts.append(f"{len(b['unbounded'])} busy periods do not converge (utilisation ≥ 1 at their "
                             f"priority): {', '.join(b['unbounded'])}")
            add(line + "; ".join(parts))
        else:
            add(f"- Verdict at {_rate(b['bitrate_bps'])}: all {n} messages meet their deadlines.")
        add("")
        add("| ID | Name | DLC | C µs | T ms | Type | R µs | Deadline ms | Slack µs | Flag |")
        add("|---|---|---:|---:|---:|---|---:|---:|---:|---|")
        for r in b["messages"]:
            add(f"| {r['id_hex']} | {r['name']} | {r['dlc']} | {_num(r['c_us'])} | {r['t_ms']} | {r['type']} | "
                f"{_num(r['r_us'])} | {_num(r['deadline_ms'], 3)} | {_num(r['slack_us'])} | {r['flag']} |")
        add("")
    if report["not_on_bus"]:
        add(f"Messages in the DBC but not sent by this fleet ({len(report['not_on_bus'])}): "
            + ", ".join(report["not_on_bus"]) + "\n")
    return "\n".join(out)


def write(report, out_dir):
    """Writes both files; returns their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    md, js = out / "bus_report.md", out / "bus_report.json"
    md.write_text(markdown(report), encoding="utf-8")
    js.write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    return md, js
