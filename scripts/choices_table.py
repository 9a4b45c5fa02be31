#!/usr/bin/env python3
"""The README's table "Which choices decide F_max", regenerated from the engine.

Each row changes one choice from buckle's default design (the paper's case, ramp 0 -> 5000 N
at 1000 N/s) and runs `buckle simulate --json` (ramp F_max) and `buckle stability --json`
(frozen-load boundary F_max_eigen and the mode that goes unstable there). Prints the Markdown
rows; standard library only.

    scripts/choices_table.py [--buckle build/bin/buckle] [--jobs 2]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

# buckle's default Q (engine/control/controller_parameters.h), for the scaled rows.
DEFAULT_Q = {
    "q1_y": 1e12, "q1_z": 1e12, "q2_y": 1e10, "q2_z": 1e10,
    "q1_dot_y": 1.0, "q1_dot_z": 1.0, "q2_dot_y": 1.0, "q2_dot_z": 1.0,
    "integral_q1_y": 1e16, "integral_q1_z": 1e16, "integral_q2_y": 1e14, "integral_q2_z": 1e14,
}


def variants():
    v = [("default", {})]
    v.append(("no command low-pass (paper-literal)", {"controller.command_lowpass_Hz": 0.0}))
    v.append(("modal basis loaded, fixed F_b = 3000 N",
              {"controller.modal_basis.mode": "fixed", "controller.modal_basis.load_N": 3000.0}))
    v.append(("modal basis following the schedule (cap 0.95 F_cr)", {"controller.modal_basis.mode": "schedule"}))
    for rule, what in [("nearest", ""), ("below", ""), ("recompute", " (CARE every 5 N)")]:
        v.append((f"switching rule {rule}{what}", {"controller.schedule.rule": rule}))
    for fc in [50, 100, 500, 1000]:
        v.append((f"f_c = {fc} Hz", {"controller.highpass_cutoff_Hz": float(fc)}))
    for fu in [100, 200, 500, 1000]:
        v.append((f"f_u = {fu} Hz", {"controller.command_lowpass_Hz": float(fu)}))
    for fs in [2, 5, 20]:
        v.append((f"sample rate {fs} kHz", {"controller.sample_rate_Hz": fs * 1000.0}))
    for fa, label in [(2000.0, "2 kHz"), (500.0, "500 Hz")]:
        v.append((f"actuator bandwidth {label}", {"controller.actuator.bandwidth_Hz": fa}))
    for scale, label in [(1e-2, "0.01"), (1e2, "100")]:
        v.append((f"all Q × {label}", {"controller.q." + k: q * scale for k, q in DEFAULT_Q.items()}))
    for scale, label in [(1e-2, "0.01"), (10.0, "10")]:
        v.append((f"integral weights × {label}",
                  {"controller.q." + k: q * scale for k, q in DEFAULT_Q.items() if k.startswith("integral")}))
    v.append(("gains designed up to 5000 N",
              {"controller.schedule.design_loads_N": [500.0 * i for i in range(11)]}))
    return v


def toml_text(overrides):
    tables = {"load": {"start_N": 0.0, "end_N": 5000.0, "ramp_rate_N_per_s": 1000.0}}
    for path, value in overrides.items():
        table, key = path.rsplit(".", 1)
        tables.setdefault(table, {})[key] = value
    lines = []
    for table, keys in tables.items():
        lines.append(f"[{table}]")
        for key, value in keys.items():
            lines.append(f"{key} = {json.dumps(value)}")
    return "\n".join(lines) + "\n"


def run(buckle, directory, index, overrides):
    path = os.path.join(directory, f"variant_{index}.toml")
    with open(path, "w") as f:
        f.write(toml_text(overrides))
    out = {}
    for command in ("simulate", "stability"):
        r = subprocess.run([buckle, command, path, "--json"], capture_output=True, text=True)
        if r.returncode not in (0, 1):
            return {"error": f"{command}: {r.stderr.strip()}"}
        out[command] = json.loads(r.stdout)
    return out


def row(name, result):
    if "error" in result:
        return f"| {name} | error: {result['error']} |"
    s, e = result["simulate"], result["stability"]
    ramp = s["controlled"] if "controlled" in s else s
    mode = e.get("unstable_mode") or {}
    where = f"{mode.get('kind', '')}, {mode.get('frequency_Hz', 0):.0f} Hz" if mode else "—"
    return (f"| {name} | {ramp['F_max_N']:.0f} | {ramp['F_max_over_F_cr']:.3f} | "
            f"{e['F_max_eigen_N']:.0f} | {e['F_max_eigen_over_F_cr']:.3f} | {where} |")


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--buckle", default=os.path.join(root, "build", "bin", "buckle"))
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    if not os.access(a.buckle, os.X_OK):
        sys.exit(f"choices_table.py: no buckle binary at {a.buckle} (build it, or pass --buckle)")
    print("| change from the default | ramp F_max [N] | / F_cr | F_max_eigen [N] | / F_cr | unstable at the boundary |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        vs = variants()
        results = pool.map(lambda iv: run(a.buckle, d, iv[0], iv[1][1]), enumerate(vs))
        for (name, _), result in zip(vs, results):
            print(row(name, result), flush=True)


if __name__ == "__main__":
    main()
