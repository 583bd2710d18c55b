"""docs/linkage_templates.png: the hardpoints of each linkage template (left side, hardpoint frame,
front view y-z and top view x-y), as the spec's [<axle>.linkage.points] names them. Data: the
shipped vehicles' sets from Project Chrono (HMMWV double wishbone, BMW E90 MacPherson strut with
its anti-roll bar, the Sedan's multilink rear: upper A-arm, lateral link_1, trailing link with the
spring and damper, toe link) and the test sets of tests/linkage_specs.py for the other templates
(the multilink of four two-force links among them).

    python scripts/linkage_templates_figure.py
"""
from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from linkage_specs import MULTILINK, SOLID_AXLE, TWIST_BEAM  # noqa: E402

from vtr_env.vehicles import get_vehicle  # noqa: E402
from vtr_env.vehicles.linkage import TEMPLATES  # noqa: E402


def main():
    hmmwv, e90 = get_vehicle("hmmwv").front.linkage, get_vehicle("e90").front.linkage
    sedan = get_vehicle("chrono_sedan").rear.linkage
    sets = {"double-wishbone (HMMWV, Chrono)": (hmmwv.points, "double-wishbone"),
            "macpherson (BMW E90 front, Chrono)": (e90.points, "macpherson"),
            "multilink: A-arm, link_1, trailing link, toe link (Sedan rear, Chrono)": (sedan.points, "multilink"),
            "multilink: four links (test set)": (MULTILINK["points"], "multilink"),
            "twist-beam (test set)": (TWIST_BEAM["points"], "twist-beam"),
            "solid-axle (test set)": (SOLID_AXLE["points"], "solid-axle")}
    fig, axes = plt.subplots(len(sets), 2, figsize=(12, 4.2 * len(sets)))
    for row, (title, (points, template)) in zip(axes, sets.items()):
        for ax, (i, j, view) in zip(row, ((1, 2, "front view (y, z)"), (1, 0, "top view (y, x)"))):
            for a, b in TEMPLATES[template]["parts"] + (("arb_pivot", "arb_arm_end"), ("arb_arm_end", "arb_link_lower")):
                if a in points and b in points:
                    ax.plot([points[a][i], points[b][i]], [points[a][j], points[b][j]], color="0.6", lw=1.5)
            for name, p in points.items():
                ax.plot(p[i], p[j], "o", color="C3" if name == "wheel_centre" else "C0", ms=4)
                ax.annotate(name, (p[i], p[j]), fontsize=7, xytext=(3, 3), textcoords="offset points")
            ax.set_title(f"{title}: {view}", fontsize=9)
            ax.set_xlabel(f"{'xyz'[i]} [m]")
            ax.set_ylabel(f"{'xyz'[j]} [m]")
            ax.set_aspect("equal")
            ax.grid(alpha=0.3)
    fig.tight_layout()
    out = ROOT / "docs" / "linkage_templates.png"
    fig.savefig(out, dpi=90)
    print(f"written {out}")


if __name__ == "__main__":
    main()
