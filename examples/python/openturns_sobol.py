#!/usr/bin/python3
"""OpenTURNS driving buckle: Sobol indices of the stability boundary F_max_eigen over stiffness
tolerances of the supports. The rotational springs k_r of support A and of support B (both
planes tied) and the piezo stacks' lateral stiffness k_p (all four tied) are uniform within
+-20 % of the paper's values on the truth model (the controller stays designed on the nominal
one); an ot.PythonFunction evaluates a whole sample at once through buckle.evaluate() (the
engine's threads), and OpenTURNS's Saltelli estimator gives the first-order and total indices.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/openturns_sobol.py [--size 64]

--size is the base sample size N (N (d + 2) evaluations, d = 3; 64: 320, about a minute on 2
cores).
"""

import argparse

import numpy as np
import openturns as ot

import buckle

STUDY = """
[study]
name = "sobol_stiffness"
[evaluate]
mode = "eigen"
passive = false
[sweep]
method = "monte_carlo"
samples = 1
[[sweep.parameter]]
path = "model.support_A.k_r_y"
tie = ["model.support_A.k_r_z"]
distribution = "uniform"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.support_B.k_r_y"
tie = ["model.support_B.k_r_z"]
distribution = "uniform"
tolerance = "± 20 %"
[[sweep.parameter]]
path = "model.support_A.k_p_y"
tie = ["model.support_A.k_p_z", "model.support_B.k_p_y", "model.support_B.k_p_z"]
distribution = "uniform"
tolerance = "± 20 %"
"""
NOMINAL = [192.4, 192.4, 2.2e7]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--size", type=int, default=64, help="base sample size N of the Saltelli design")
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    study = buckle.Study.from_toml(STUDY, name="openturns_sobol")
    names = study.sweep_parameters

    def f_sample(x):
        r = buckle.evaluate(study, np.asarray(x, dtype=float))
        bad = r["status"] != "ok"
        if bad.any():
            raise RuntimeError(f"{bad.sum()} rows failed: {r['message'][bad][0]}")
        return r["F_max_eigen_N"].reshape(-1, 1)

    model = ot.PythonFunction(len(names), 1, func_sample=f_sample)
    model.setInputDescription([n.replace(".", "_") for n in names])
    model.setOutputDescription(["F_max_eigen_N"])
    dist = ot.ComposedDistribution([ot.Uniform(0.8 * v, 1.2 * v) for v in NOMINAL])
    ot.RandomGenerator.SetSeed(a.seed)
    experiment = ot.SobolIndicesExperiment(dist, a.size)
    X = experiment.generate()
    Y = model(X)
    sobol = ot.SaltelliSensitivityAlgorithm(X, Y, a.size)
    first, total = sobol.getFirstOrderIndices(), sobol.getTotalOrderIndices()
    y = np.array(Y).ravel()
    print(f"F_max_eigen over {X.getSize()} evaluations: mean {y.mean():.1f} N, std {y.std(ddof=1):.2f} N")
    print(f"{'parameter':28s} {'first order':>12s} {'total':>8s}")
    for k, n in enumerate(names):
        print(f"{n:28s} {first[k]:12.3f} {total[k]:8.3f}")


if __name__ == "__main__":
    main()
