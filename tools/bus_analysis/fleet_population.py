"""Which DBC messages a given fleet actually puts on the bus.

The DBC reserves IDs for up to FAMILY_STRIDE (32) instances of every per-vehicle family; a fleet
of N UAVs sends only instances 0..N-1 of the per-UAV families (tools/dbc/fleet_frames.py:
`instances=FLEET_UAVS`), likewise for UGVs. This table is the one thing taken from the plan rather
than from the DBC; tests/bus_analysis checks it against fleet_frames.py.
"""
from collections import defaultdict

# FleetFamily -> the population whose size gives its instance count.
POPULATION_OF_FAMILY = {
    "UAV_Setpoint": "uavs",
    "UAV_State": "uavs",
    "SIM_SignalSense": "uavs",      # sim -> UAV i (its sensing disk)
    "SIM_ObstacleSense": "uavs",
    "SIM_ObstacleMotion": "uavs",
    "UAV_Centroid": "uavs",
    "UAV_SignalDet": "uavs",
    "UAV_ObstacleDet": "uavs",
    "UAV_ObstacleMotion": "uavs",
    "UAV_Handoff": "uavs",
    "UAV_Status": "uavs",
    "UGV_Setpoint": "ugvs",
    "UGV_State": "ugvs",
    "UGV_Status": "ugvs",
    "MON_Advice": "ugvs",           # monitor -> UGV i, every planning tick
    "MON_Target": "ugvs",
    "MON_Robustness": "formulas",   # one ID per formula of the monitor's spec
    "MON_Members": "formulas",
}

# sim_host/scenarios/paper_default.json (paper §4: 20 UAVs, 20 UGVs) and the 8 formulas of
# specs/phi.sastl, the spec the mission's monitor runs.
DEFAULT_POPULATION = {"uavs": 20, "ugvs": 20, "formulas": 8}


def select_on_bus(messages, population, family_instances=None):
    """Splits the DBC messages into (on_bus, not_on_bus, problems).

    population: {"uavs": n, "ugvs": n}; family_instances: {family: n} overrides (also for families
    this table does not know). A family with a single message at instance 0 is a single frame and is
    always on the bus. problems name the family and say what is missing.
    """
    family_instances = dict(family_instances or {})
    by_family = defaultdict(list)
    for m in messages:
        by_family[m.family].append(m)
    on_bus, off_bus, problems = [], [], []
    for family, members in by_family.items():
        if family in family_instances:
            count, why = family_instances.pop(family), f"--instances {family}"
        elif family in POPULATION_OF_FAMILY or members[0].secoc_auth_of in POPULATION_OF_FAMILY:
            # A SecOC authenticator family has the population of the family it follows.
            key = POPULATION_OF_FAMILY.get(family) or POPULATION_OF_FAMILY[members[0].secoc_auth_of]
            count, why = population[key], f"--{key} {population[key]}"
        elif len(members) == 1 and members[0].instance == 0:
            count, why = 1, "single frame"
        else:
            problems.append(f"family {family} ({members[0].name}, {len(members)} messages): no population "
                            f"known for it; pass --instances {family}=N")
            continue
        seen = defaultdict(list)
        for m in members:
            seen[m.instance].append(m.name)
        for inst, names in sorted(seen.items()):
            if len(names) > 1:
                problems.append(f"family {family}: messages {', '.join(names)} all claim FleetInstance {inst}")
        missing = [i for i in range(count) if i not in seen]
        if missing:
            problems.append(f"family {family}: {why} needs instances 0..{count - 1}, the DBC lacks "
                            f"{', '.join(str(i) for i in missing[:8])}{' ...' if len(missing) > 8 else ''}")
        for m in members:
            (on_bus if m.instance < count else off_bus).append(m)
    for family in family_instances:
        problems.append(f"--instances {family}: no such FleetFamily in the DBC")
    key = lambda m: m.can_id  # noqa: E731
    return sorted(on_bus, key=key), sorted(off_bus, key=key), problems
