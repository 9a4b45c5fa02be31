#!/usr/bin/python3
"""SciPy tuning the controller through buckle.stability(): the weights on q_1 (controller.q.q1_y
and q1_z together) and on its integral (integral_q1_y and _z together), as log10, chosen by
Nelder-Mead for the largest frozen-load stability boundary F_max_eigen of the paper's beam.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/scipy_tune_q.py [--evaluations 40]
"""

import argparse

import numpy as np
from scipy.optimize import minimize

import buckle


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--evaluations", type=int, default=40, help="most stability() calls of the search")
    a = p.parse_args()
    history = []

    def negative_boundary(x):
        s = buckle.Study()
        for plane in ("y", "z"):
            s.set(f"controller.q.q1_{plane}", 10.0 ** x[0]).set(f"controller.q.integral_q1_{plane}", 10.0 ** x[1])
        try:
            F = buckle.stability(s, margins=False)["F_max_eigen_N"]
        except buckle.ComputationError:  # a weight pair the CARE refuses
            F = 0.0
        history.append((x[0], x[1], F))
        return -F

    x0 = np.array([12.0, 16.0])  # the paper's defaults, 1e12 and 1e16
    res = minimize(negative_boundary, x0, method="Nelder-Mead",
                   options={"maxfev": a.evaluations, "xatol": 0.05, "fatol": 0.5, "initial_simplex":
                            [x0, x0 + [0.5, 0.0], x0 + [0.0, 0.5]]})
    print(f"start: q1 = 1e{x0[0]:.2f}, integral q1 = 1e{x0[1]:.2f}: F_max_eigen {history[0][2]:.1f} N")
    print(f"best:  q1 = 1e{res.x[0]:.2f}, integral q1 = 1e{res.x[1]:.2f}: F_max_eigen {-res.fun:.1f} N "
          f"({len(history)} evaluations)")


if __name__ == "__main__":
    main()
