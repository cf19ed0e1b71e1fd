"""Named weight sets. Costs carry negative weights; see each term's docstring for its unit."""

from __future__ import annotations

PRESETS: dict[str, dict[str, float]] = {
    # the box study's four terms (appendix); the weights and the success bonus are boxpush2d's choice:
    # the paper tunes a standard weight set (section 5) without publishing it
    "box_manipulation": {
        "forward": 1.0,
        "orientation": 0.1,
        "collision": -1.0,
        "time": -0.1,
        "success": 10.0,
    },
    "navigation": {  # boxpush2d's choice
        "forward": 1.0,
        "collision": -1.0,
        "time": -0.1,
        "success": 5.0,
    },
    # the physics-aware study: friction bands
    "friction_basic": {
        "success": 10.0,
        "wall_collision": -10.0,
        "pushing": -0.5,
        "not_pushing": -1.0,
    },
    "friction_energy": {
        "success": 10.0,
        "wall_collision": -10.0,
        "energy": -0.5,
        "not_pushing": -1.0,
    },
    # the physics-aware study: variable mass (success_energy is boxpush2d's reading of "100 c(tau)")
    "mass_basic": {"success": 100.0, "wall_collision": -10.0},
    "mass_energy": {"success_energy": 100.0, "wall_collision": -10.0},
    # the exploration study: r = 5 c_t - (0.1 c_o + 0.001 t) (section 5.2); harder: p = p_offset + c_o (6.3)
    "exploration": {"target": 5.0, "collisions": -0.1, "step": -0.001},
    "exploration_hard": {"target": 5.0, "collision_hard": -1.0, "step": -0.001},
}
