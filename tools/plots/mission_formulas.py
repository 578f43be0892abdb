"""What a mission's outputs mean: the paper's formulas phi1..phi4 (title, meaning, how their
robustness is drawn), the figure files with their captions, the target-correction reasons.
Shared by mission_figures.py and mission_summary.py."""
from dataclasses import dataclass

REASON_TEXT = {"inside_obstacle": "the original lies inside an obstacle",
               "inside_margin": "the original lies within an obstacle's safety margin",
               "moving_track": "the original lies on a moving obstacle's track"}
FIGURES = {"fig2": ("fig2_voronoi.png", "Fig. 2 — Voronoi cells at t = 0, t_c/2, t_c"),
           "fig2_3d": ("fig2_density_3d.png", "Fig. 2 (3-D) — density φ(q) and the UAVs at t_c"),
           "fig3": ("fig3_trajectories.png", "Fig. 3 — UAV and centroid trajectories"),
           "fig4": ("fig4_ugv_paths.png", "Fig. 4 — environment and UGV paths"),
           "fig5": ("fig5_robustness.png", "Fig. 5 — robustness of φ1–φ4")}


@dataclass
class Formula:
    title: str
    meaning: str
    agent_kind: str
    bound: str   # the aggregate's bound drawn: "lower" for Eventually, "upper" for Always
    scale: str
    instantaneous: bool = False  # per-agent rows hold the body's value now, not a running bound


FORMULAS = {
    "phi1": Formula("φ1 signal coverage",
                    "every signal has a UAV within 3σ of it at some time in [0, t_c]",
                    "signal", "lower", "linear"),
    "phi2": Formula("φ2 UAV convergence",
                    "every UAV comes within ε of its Voronoi centroid at some time in [0, t_c]",
                    "UAV", "lower", "symlog"),
    "phi3": Formula("φ3 obstacle avoidance",
                    "no UGV is inside an obstacle at any time in [t_c, t_f]",
                    "UGV", "upper", "linear", instantaneous=True),
    "phi4": Formula("φ4 target reaching",
                    "every UGV comes within ε of its target x* at some time in [t_c, t_f]",
                    "UGV", "lower", "symlog"),
}
