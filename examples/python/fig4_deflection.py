#!/usr/bin/python3
"""The paper's Fig. 4 from Python: midspan deflection |w_c| over the axial load F_x of the
passive and the integral-LQR-controlled beam-column (the paper's case: N = 35, F_imp = 2 N at
234 deg, 1000 N/s), from buckle.simulate()'s traces, with F_cr, F_adm (passive) and F_max marked.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/fig4_deflection.py [-o fig4.png] [--ramp-rate 1000]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import buckle  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-o", "--output", default="fig4_deflection.png")
    p.add_argument("--ramp-rate", type=float, default=1000.0, help="load.ramp_rate_N_per_s (a faster ramp is quicker)")
    a = p.parse_args()
    study = buckle.Study().set("load.ramp_rate_N_per_s", a.ramp_rate)
    r = buckle.simulate(study)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for kind, style in (("passive", "C0"), ("controlled", "C3")):
        t = r["traces"][kind]
        ax.plot(t["F_x_N"], 1e3 * np.hypot(t["v_c_m"], t["w_c_m"]), style, label=kind)
    ax.axhline(1e3 * 5e-4, color="0.5", ls=":", label="admissible 0.5 mm")
    for x, name in ((r["F_cr_N"], "F_cr"), (r["F_adm_passive_N"], "F_adm"), (r["F_max_N"], "F_max")):
        ax.axvline(x, color="0.3", ls="--", lw=0.8)
        ax.annotate(f"{name} = {x:.0f} N", (x, 0.55), rotation=90, ha="right", va="bottom", fontsize=8)
    ax.set_xlabel("axial load F_x [N]")
    ax.set_ylabel("midspan deflection |(v_c, w_c)| [mm]")
    ax.set_ylim(0, 0.8)
    ax.legend(loc="upper left")
    ax.set_title("paper Fig. 4a: passive and controlled beam-column")
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"F_cr {r['F_cr_N']:.1f} N, passive F_adm {r['F_adm_passive_N']:.1f} N, controlled F_max {r['F_max_N']:.1f} N"
          f" -> {a.output}")


if __name__ == "__main__":
    main()
