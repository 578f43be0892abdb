"""The fleet's CAN plan (docs/design.md §5) as data: every frame family, its signals and rates.

This file is the source of the plan. tools/dbc/generate_dbc.py turns it into can_dbc/fleet.dbc
(committed, for CAN tools; the test dbc_matches_plan fails when the two differ), and the C++
codecs, named values and per-role routing tables are generated from that DBC
(tools/dbc/generate_codecs.py). Edit here, regenerate the DBC, commit both.

What a field's values mean is declared here once, as the signal's value table (DBC VAL_):
  table="Verdict"   an enumeration: every code is named; one C++ enum class per table name
                    (signals sharing a table name must have the same table)
  values={...}      without a table name: special raw values of a measurement (the field's
                    ends that stand for +-infinity or saturation, a code such as "aggregate"),
                    generated as named constants of the family's struct
  saturate=True     the encoder clamps finite values beyond the field's range to its ends (the
                    ends then mean "at least / at most"); NaN and inf are still refused
Who sends and who listens is declared per family (sender, receivers), written to the DBC's
transmitters and receivers, and generated as per-role sender and acceptance-filter tables.

Layout rules shared by every frame (AUTOSAR E2E profile-1 style):
  byte 0      Crc8          CRC-8/SAE-J1850 over the 16-bit Data ID (= CAN ID) and bytes 1..DLC-1
  byte 1 0..3 AliveCounter  0..15, +1 per transmission of that ID
  bit 12..    payload, little-endian (Intel) signals packed in declaration order

Authenticator frames (SecOC, firmware/secoc/README.md) are the exception: no E2E header, the
layout of firmware/core/secoc.hpp, one per protected message at its ID + SECOC_AUTH_OFFSET.
"""
from dataclasses import dataclass, field
from typing import List, Optional

FLEET_UAVS = 20
FLEET_UGVS = 20
FAMILY_STRIDE = 0x20  # IDs reserved per per-vehicle family: room for 32 vehicles
MAX_FORMULAS = 12     # per-formula monitor families: firmware/monitor/limits.hpp kMaxFormulas
# SecOC: the authenticator of protected message ID p is sent as p + SECOC_AUTH_OFFSET. 0x480 is a
# multiple of FAMILY_STRIDE (a family's acceptance filter maps onto its authenticators' one) and
# puts every authenticator above the status frames (0x400..0x441) and below 0x7FF.
SECOC_AUTH_OFFSET = 0x480
# What can stop, end or steer the mission or change a verdict (firmware/secoc/README.md).
SECOC_PROTECTED = ("SIM_Sync", "UAV_Setpoint", "UGV_Setpoint", "UAV_State", "UGV_State", "UAV_Handoff", "MON_Advice",
                   "MON_Target", "MON_Robustness", "MON_Verdict", "MON_Members")

# Resolutions fixed by docs/design.md §5: positions <= 2 mm, velocities <= 1 mm/s.
POS_FACTOR = 0.002
POS_OFFSET = -15.5   # 16 bits x 2 mm = 131.07 m: Q = [0, 100] m plus 15.5 m either side
POS_MIN, POS_MAX = -15.5, 115.5
VEL_FACTOR = 0.001
VEL_MIN, VEL_MAX = -20.0, 20.0


@dataclass
class Signal:
    name: str
    length: int
    factor: float = 1.0
    offset: float = 0.0
    minimum: float = 0.0
    maximum: Optional[float] = None   # None: the raw range's top
    signed: bool = False
    unit: str = ""
    comment: str = ""
    start: int = -1                   # assigned by pack()
    big_endian: bool = False          # Motorola byte order (start = most significant bit)
    values: dict = field(default_factory=dict)  # raw value -> snake_case name (DBC VAL_)
    table: str = ""                   # enumeration name (C++ enum class); "" = special values only
    saturate: bool = False            # encoder clamps finite values to [minimum, maximum]


@dataclass
class Family:
    name: str             # message name, or stem of NAME_00..NAME_nn for per-vehicle families
    base_id: int
    instances: int        # 1 = single message; >1 = one ID per vehicle (base_id + index)
    sender: str           # node name; "{i}" is replaced by the two-digit index
    cycle_ms: int         # GenMsgCycleTime: period, or minimum inter-arrival for event frames
    send_type: str        # "Cyclic" or "Event"
    comment: str
    signals: List[Signal] = field(default_factory=list)
    # Roles that listen: "SIM", "MONITOR", "UAV"/"UGV" (every vehicle hears every instance) or
    # "UAV:own"/"UGV:own" (vehicle i hears instance i only). Nothing: no node listens.
    receivers: tuple = ()
    e2e: bool = True                  # Crc8 + AliveCounter header; False: signals carry their start
    secoc_auth_of: str = ""           # authenticator family: the family it authenticates

    def pack(self):
        if not self.e2e:
            self.dlc = max(last_byte(s) for s in self.signals) + 1
            return self
        bit = 12
        for s in self.signals:
            s.start = bit
            bit += s.length
        if bit > 64:
            raise ValueError(f"{self.name}: {bit} bits do not fit 8 bytes")
        self.dlc = (bit + 7) // 8
        return self


def last_byte(sig):
    """Index of the last byte a signal touches (Intel: counted up; Motorola: bytes after start's)."""
    if not sig.big_endian:
        return (sig.start + sig.length - 1) // 8
    return sig.start // 8 + (sig.length - (sig.start % 8 + 1) + 7) // 8


def position(name, what):
    return Signal(name, 16, POS_FACTOR, POS_OFFSET, POS_MIN, POS_MAX, unit="m", comment=what)


def velocity(name, what):
    return Signal(name, 16, VEL_FACTOR, 0.0, VEL_MIN, VEL_MAX, signed=True, unit="m/s", comment=what)


def tick_echo():
    return Signal("TickEcho", 8, comment="low 8 bits of the SYNC tick this frame belongs to")


def uav(i):
    return f"UAV_{i:02d}"


def families():
    f = []
    add = f.append
    add(Family("SIM_Sync", 0x010, 1, "SIM", 100, "Cyclic",
               "Time master tick (docs/design.md §6): nodes compute their step after SYNC",
               receivers=("UAV", "UGV", "MONITOR"), signals=[
                   Signal("Tick", 32, maximum=4294967295, comment="tick number since mission start"),
                   Signal("TickPeriod", 10, minimum=1, maximum=1000, unit="ms", comment="simulated time per tick"),
                   Signal("Phase", 2, maximum=2, comment="0 coverage [0,t_c), 1 planning [t_c,t_f], 2 ended",
                          values={0: "coverage", 1: "planning", 2: "ended"}, table="Phase"),
               ]))
    add(Family("UAV_Setpoint", 0x080, FLEET_UAVS, "UAV_{i}", 100, "Cyclic",
               "UAV velocity command, eq. (9) saturated (node -> sim)", receivers=("SIM",), signals=[
                   velocity("VelX", "commanded ground velocity x"),
                   velocity("VelY", "commanded ground velocity y"),
                   tick_echo(),
               ]))
    add(Family("UGV_Setpoint", 0x0A0, FLEET_UGVS, "UGV_{i}", 100, "Cyclic",
               "UGV velocity command, QP (21)-(22) solution (node -> sim)", receivers=("SIM",), signals=[
                   velocity("VelX", "commanded velocity x"),
                   velocity("VelY", "commanded velocity y"),
                   tick_echo(),
               ]))
    add(Family("UAV_State", 0x100, FLEET_UAVS, "SIM", 100, "Cyclic",
               "UAV ground-projected position x^a (sim -> all)", receivers=("UAV", "MONITOR"), signals=[
                   position("PosX", "ground position x"),
                   position("PosY", "ground position y"),
                   tick_echo(),
               ]))
    add(Family("UGV_State", 0x120, FLEET_UGVS, "SIM", 100, "Cyclic",
               "UGV position x^b (sim -> all)", receivers=("UGV", "MONITOR"), signals=[
                   position("PosX", "position x"),
                   position("PosY", "position y"),
                   tick_echo(),
               ]))
    signal_fields = lambda: [
        Signal("SignalIndex", 4, maximum=15, comment="signal number in the scenario"),
        position("PosX", "signal centre x^s"),
        position("PosY", "signal centre y^s"),
        Signal("Sigma", 12, 0.01, 0.0, 0.01, 40.95, unit="m", comment="signal standard deviation sigma (eq. 4)"),
    ]
    obstacle_fields = lambda: [
        Signal("ObstacleIndex", 4, maximum=15, comment="obstacle number in the scenario"),
        position("PosX", "obstacle centre x^o at the time of the frame"),
        position("PosY", "obstacle centre y^o at the time of the frame"),
        Signal("Radius", 12, 0.01, 0.0, 0.0, 40.95, unit="m", comment="obstacle radius r_o"),
    ]
    motion_fields = lambda: [
        Signal("ObstacleIndex", 4, maximum=15, comment="obstacle number in the scenario"),
        velocity("VelX", "obstacle velocity x (0 for static obstacles)"),
        velocity("VelY", "obstacle velocity y"),
    ]
    add(Family("SIM_SignalSense", 0x140, FLEET_UAVS, "SIM", 100, "Event",
               "a signal inside UAV i's sensing disk r_s (sim -> UAV i)", signal_fields(), receivers=("UAV:own",)))
    add(Family("SIM_ObstacleSense", 0x160, FLEET_UAVS, "SIM", 100, "Event",
               "an obstacle inside UAV i's sensing disk r_s (sim -> UAV i)", obstacle_fields(), receivers=("UAV:own",)))
    add(Family("SIM_ObstacleMotion", 0x180, FLEET_UAVS, "SIM", 100, "Event",
               "velocity of the obstacle last sensed by UAV i (sim -> UAV i)", motion_fields(), receivers=("UAV:own",)))
    add(Family("UAV_Centroid", 0x1A0, FLEET_UAVS, "UAV_{i}", 100, "Cyclic",
               "centroid c_V and mass M_V of UAV i's cell, eq. (8) (for phi2)", receivers=("SIM", "MONITOR"), signals=[
                   position("CentroidX", "centroid c_V x"),
                   position("CentroidY", "centroid c_V y"),
                   Signal("MassLog10", 12, 0.01, -40.0, -40.0, 0.95,
                          comment="log10 of the cell mass M_V, eq. (8a); -40 for M_V <= 1e-40"),
                   tick_echo(),
               ]))
    add(Family("UAV_SignalDet", 0x1C0, FLEET_UAVS, "UAV_{i}", 100, "Event",
               "a signal UAV i detected, shared with the fleet", signal_fields(), receivers=("UAV",)))
    add(Family("UAV_ObstacleDet", 0x1E0, FLEET_UAVS, "UAV_{i}", 100, "Event",
               "an obstacle UAV i detected; re-sent at t_c as the handoff obstacle list", obstacle_fields(),
               receivers=("UAV", "UGV")))
    add(Family("UAV_ObstacleMotion", 0x200, FLEET_UAVS, "UAV_{i}", 100, "Event",
               "velocity of the obstacle in UAV i's last UAV_ObstacleDet", motion_fields(), receivers=("UAV", "UGV")))
    add(Family("UAV_Handoff", 0x220, FLEET_UAVS, "UAV_{i}", 1000, "Event",
               "at t_c: UAV i's target x* (its final ground position) for its UGV; sent once per mission",
               receivers=("SIM", "MONITOR", "UGV"), signals=[
                   position("TargetX", "target x*"),
                   position("TargetY", "target y*"),
                   Signal("UgvIndex", 5, maximum=31, comment="UGV assigned to this target (paper: UGV i)"),
                   Signal("ObstacleCount", 5, maximum=16, comment="obstacles in the list that follows"),
               ]))
    add(Family("MON_Advice", 0x240, FLEET_UGVS, "MONITOR", 100, "Cyclic",
               "every planning tick, per UGV: its robustness in the advice formula (phi3's body, per member, "
               "from the SaSTL engine), the trend, and in monitored mode the advice (Table 2 adjustment)",
               receivers=("SIM", "UGV:own"), signals=[
                   Signal("Rho", 16, 0.01, 0.0, -300.0, 300.0, signed=True, unit="m",
                          comment="robustness of the advice formula's binder body for this UGV at the sample; "
                                  "+-300 = saturated",
                          values={-30000: "saturated_below", 30000: "saturated_above"}, saturate=True),
                   Signal("RhoRate", 14, VEL_FACTOR, 0.0, -8.0, 8.0, signed=True, unit="m/s",
                          comment="least-squares trend of Rho over the policy's window; +-8 = saturated",
                          values={-8000: "saturated_below", 8000: "saturated_above"}, saturate=True),
                   Signal("MarginAdd", 8, 0.01, 0.0, 0.0, 2.55, unit="m",
                          comment="added to the margin of the UGV's obstacle barriers (ramped)", saturate=True),
                   Signal("GammaScale", 6, 1.0 / 63.0, 0.0, 0.0, 1.0, comment="multiplies the class-K gain; 1 = none",
                          values={63: "none"}, saturate=True),
                   Signal("Level", 2, maximum=2, comment="0 clear, 1 warning, 2 critical",
                          values={0: "clear", 1: "warning", 2: "critical"}, table="AdviceLevel"),
               ]))
    add(Family("MON_Target", 0x260, FLEET_UGVS, "MONITOR", 1000, "Event",
               "corrected target x* for UGV i: the handoff's target fails phi3's predicate with clearance "
               "(inside an obstacle, its margin, or a moving obstacle's track); at most once per second per UGV",
               receivers=("SIM", "UGV:own"), signals=[
                   position("TargetX", "corrected target x"),
                   position("TargetY", "corrected target y"),
                   Signal("Reason", 2, maximum=3, comment="1 inside obstacle, 2 inside margin, 3 on a moving obstacle's track",
                          values={0: "none", 1: "inside_obstacle", 2: "inside_margin", 3: "moving_track"},
                          table="TargetReason"),
               ]))
    add(Family("MON_Robustness", 0x310, MAX_FORMULAS, "MONITOR", 200, "Cyclic",
               "every 2nd tick, per formula f (the spec's order): online robustness interval of rho(phi_f, 0)",
               receivers=("SIM",), signals=[
                   Signal("RobLower", 20, 0.001, 0.0, -500.0, 500.0, signed=True, unit="m",
                          comment="lower bound of the robustness; -500 = unbounded", values={-500000: "unbounded_below", 500000: "unbounded_above"}, saturate=True),
                   Signal("RobUpper", 20, 0.001, 0.0, -500.0, 500.0, signed=True, unit="m",
                          comment="upper bound of the robustness; 500 = unbounded", values={-500000: "unbounded_below", 500000: "unbounded_above"}, saturate=True),
                   Signal("Verdict", 2, maximum=3, comment="0 open, 1 satisfied, 2 violated, 3 unknown",
                          values={0: "open", 1: "satisfied", 2: "violated", 3: "unknown"}, table="Verdict"),
               ]))
    add(Family("MON_Members", 0x330, MAX_FORMULAS, "MONITOR", 500, "Cyclic",
               "every 5th tick, per formula f: values of up to three members of its outermost binder "
               "(per signal, UAV or UGV), members in rotation", receivers=("SIM",), signals=[
                   Signal("FirstMember", 6, maximum=63, comment="member (slot) index of Value0"),
                   Signal("Count", 2, maximum=3, comment="values in this frame"),
                   Signal("Exact", 2, maximum=1, comment="1: final values at the sample; 0: lower bounds so far"),
                   Signal("Value0", 14, 0.02, 0.0, -163.84, 163.82, signed=True, unit="m",
                          comment="member value (its lower bound when not exact); -163.84 = unbounded below",
                          values={-8192: "unbounded_below", 8191: "saturated_above"}, saturate=True),
                   Signal("Value1", 14, 0.02, 0.0, -163.84, 163.82, signed=True, unit="m", comment="next member",
                          values={-8192: "unbounded_below", 8191: "saturated_above"}, saturate=True),
                   Signal("Value2", 14, 0.02, 0.0, -163.84, 163.82, signed=True, unit="m", comment="next member",
                          values={-8192: "unbounded_below", 8191: "saturated_above"}, saturate=True),
               ]))
    add(Family("MON_Verdict", 0x320, 1, "MONITOR", 1000, "Event",
               "final report line: robustness of one formula and what decided it", receivers=("SIM",), signals=[
                   Signal("Formula", 4, maximum=15, comment="formula number (specs/)"),
                   Signal("Agent", 6, maximum=63, comment="agent that decided it; 63 = the aggregate (no single agent)",
                          values={63: "aggregate"}),
                   Signal("Robustness", 20, 0.001, 0.0, -500.0, 500.0, signed=True, unit="m",
                          comment="final robustness", values={-500000: "unbounded_below", 500000: "unbounded_above"}, saturate=True),
                   Signal("DecidedAt", 16, 0.01, 0.0, 0.0, 655.35, unit="s", comment="time the verdict was decided",
                          values={65535: "saturated"}, saturate=True),
                   Signal("Verdict", 2, maximum=3, comment="0 open, 1 satisfied, 2 violated, 3 unknown",
                          values={0: "open", 1: "satisfied", 2: "violated", 3: "unknown"}, table="Verdict"),
               ]))
    status_fields = lambda: [
        Signal("StepTime", 16, maximum=65535, unit="us", comment="last step's CPU time"),
        Signal("StepTimeMax", 16, maximum=65535, unit="us", comment="worst step's CPU time"),
        Signal("Overruns", 8, maximum=255, comment="steps past their deadline (saturating)"),
        Signal("RxRejected", 8, maximum=255, comment="frames rejected by E2E/range checks (saturating)"),
    ]
    add(Family("UAV_Status", 0x400, FLEET_UAVS, "UAV_{i}", 1000, "Cyclic",
               "UAV node health and step timing (docs/design.md §6)", status_fields()))
    add(Family("UGV_Status", 0x420, FLEET_UGVS, "UGV_{i}", 100, "Cyclic",
               "UGV planner status: QP outcome and step timing", receivers=("SIM",), signals=[
                   Signal("Slack", 12, 0.001, 0.0, 0.0, 4.095, comment="QP slack delta (eq. 21-22); 4.095 = saturated",
                          values={4095: "saturated"}, saturate=True),
                   Signal("ActiveRows", 5, maximum=31, comment="active constraints at the QP solution"),
                   Signal("QpIterations", 6, maximum=63, comment="active-set iterations"),
                   Signal("QpStatus", 2, maximum=3,
                          comment="0 optimal, 1 infeasible, 2 iteration limit, 3 not run (outside planning, or the "
                                  "QP refused its input)",
                          values={0: "optimal", 1: "infeasible", 2: "iteration_limit", 3: "not_run"}, table="QpStatus"),
                   Signal("Flags", 3, maximum=7, comment="bit0 target reached, bit1 stopped at boundary, bit2 advised",
                          values={1: "target_reached", 2: "stopped_at_boundary", 4: "advised"}),
                   Signal("StepTime", 16, maximum=65535, unit="us", comment="last step's CPU time"),
               ]))
    add(Family("MON_Status", 0x440, 1, "MONITOR", 1000, "Cyclic",
               "monitor node health and tick timing", status_fields(), receivers=("SIM",)))
    add(Family("SIM_Status", 0x441, 1, "SIM", 1000, "Cyclic",
               "simulator health: frames missed by the lockstep wait", [
                   Signal("MissingFrames", 16, maximum=65535, comment="expected node frames not received"),
                   Signal("DeadNodes", 6, maximum=63, comment="nodes declared lost"),
                   Signal("StepTime", 16, maximum=65535, unit="us", comment="last tick's CPU time"),
               ]))
    f = [x.pack() for x in f]
    return f + [secoc_authenticator(x) for x in f if x.name in SECOC_PROTECTED]


def secoc_authenticator(fam):
    """The authenticator family of a protected family (firmware/core/secoc.hpp layout: freshness
    bits 0..7, then the 32-bit truncated MAC most significant byte first). Same sender, rate and
    send type as the frames it follows."""
    mac = Signal("Mac", 32, maximum=4294967295, comment="SipHash-2-4 MAC over Data ID | payload | freshness, "
                                                         "its 32 most significant bits")
    mac.start = 15           # Motorola (big-endian): most significant bit = bit 7 of byte 1
    mac.big_endian = True
    low8 = Signal("FreshnessLow8", 8, maximum=255, comment="bits 0..7 of the freshness (SYNC tick) the MAC covers")
    low8.start = 0
    return Family(fam.name + "_Auth", fam.base_id + SECOC_AUTH_OFFSET, fam.instances, fam.sender, fam.cycle_ms,
                  fam.send_type, f"SecOC authenticator of {fam.name} (sent right after it)", [low8, mac],
                  receivers=fam.receivers, e2e=False, secoc_auth_of=fam.name).pack()


def ugv(i):
    return f"UGV_{i:02d}"


def nodes():
    return ["SIM", "MONITOR"] + [uav(i) for i in range(FLEET_UAVS)] + [ugv(i) for i in range(FLEET_UGVS)]


def receiver_nodes(fam, instance):
    """The DBC receivers of message `instance` of fam (its receivers roles expanded to node names)."""
    out = []
    for r in fam.receivers:
        role, _, scope = r.partition(":")
        if role in ("SIM", "MONITOR") and not scope:
            out.append(role)
        elif role in ("UAV", "UGV") and scope in ("", "own"):
            name, count = (uav, FLEET_UAVS) if role == "UAV" else (ugv, FLEET_UGVS)
            out += [name(instance)] if scope == "own" else [name(k) for k in range(count)]
        else:
            raise ValueError(f"{fam.name}: receiver '{r}' is not SIM, MONITOR, UAV[:own] or UGV[:own]")
    return out
