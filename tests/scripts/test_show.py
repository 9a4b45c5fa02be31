"""`buckle show STUDY` (engine/study/study_show.h): TOML that parses, with every key's value as
the reader resolved it, its unit, and "(default)" exactly where the file does not set the key;
the sweep with what each parameter applies to."""

import os
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _buckle():
    for candidate in (os.environ.get("BUCKLE_BIN"), ROOT / "build-ci" / "bin" / "buckle",
                      ROOT / "build" / "bin" / "buckle"):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    pytest.fail("no buckle binary: set BUCKLE_BIN or build (scripts/test.sh builds build-ci)")


def show(path):
    r = subprocess.run([_buckle(), "show", str(path)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_show_resolves_every_key_and_marks_defaults(tmp_path):
    study = tmp_path / "s.toml"
    study.write_text('[study]\nname = "s"\n[model]\nnodes = 15\n[model.support_A]\nk_r_y = 150.0\n'
                     '[sweep]\nmethod = "grid"\n[[sweep.parameter]]\npath = "model.support_B.k_r_z"\n'
                     'linspace = [100, 300, 5]\napplies_to = "both"\n')
    text = show(study)
    t = tomllib.loads(text)
    assert t["model"]["nodes"] == 15
    assert t["model"]["support_A"]["k_r_y"] == 150.0
    assert t["model"]["support_B"]["k_r_y"] == 192.4            # the paper's value
    assert t["model"]["beam_youngs_modulus_Pa"] == 75.8e9
    assert t["controller"]["kind"] == "integral_lqr"
    lines = {line.split(" = ")[0]: line for line in text.splitlines() if " = " in line}
    assert "(default)" not in lines["nodes"] and "(default)" in lines["beam_length_m"]
    assert "[N m/rad]" in lines["k_r_y"]
    assert t["sweep"]["method"] == "grid"
    assert t["sweep"]["parameter"][0]["path"] == "model.support_B.k_r_z"
    assert t["sweep"]["parameter"][0]["applies_to"] == "both"
    assert "5 samples in the plan" in text
    assert "the simulated structure and the design model" in text


def test_show_every_example_study():
    for path in sorted((ROOT / "studies").glob("*.toml")):
        tomllib.loads(show(path))  # parses


def test_show_marks_overrides_reads_stdin_and_resolves_the_sweep(tmp_path):
    text = ('[study]\nname = "s"\n[model]\nnodes = 15\n'
            '[sweep]\nmethod = "grid"\n[[sweep.parameter]]\npath = "model.support_B.k_r_z"\n'
            'linspace = [100, 300, 5]\n')
    r = subprocess.run([_buckle(), "show", "-", "--set", "model.nodes=17", "--set", "controller.kind=lqr"],
                       input=text, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    t = tomllib.loads(r.stdout)
    assert t["model"]["nodes"] == 17
    assert t["controller"]["kind"] == "lqr"
    assert t["sweep"]["parameter"][0]["values"] == [100.0, 150.0, 200.0, 250.0, 300.0]
    lines = {line.split(" = ")[0]: line for line in r.stdout.splitlines() if " = " in line}
    assert lines["nodes"].endswith("(--set model.nodes=17)")
    assert lines["kind"].endswith("(--set controller.kind=lqr)")
    assert r.stdout.startswith("# <stdin> as buckle resolves it")
    # A bad override: exit 2, the override named.
    bad = subprocess.run([_buckle(), "show", "-", "--set", "model.nodes=-3"], input=text,
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2
    assert bad.stderr.startswith("buckle: error: --set model.nodes=-3: model.nodes = -3: ")


def test_show_states_the_morris_plan(tmp_path):
    """A morris sweep: trajectories, levels, bootstrap (as TOML) and r (P + 1) evaluations."""
    study = tmp_path / "morris.toml"
    study.write_text('[sweep]\nmethod = "morris"\nsamples = 8\nlevels = 6\n[[sweep.parameter]]\n'
                     'path = "model.support_A.k_r_y"\ntolerance = "± 5 %"\n[[sweep.parameter]]\n'
                     'path = "imperfection.force_N"\ntolerance = "± 10 %"\n')
    text = show(study)
    t = tomllib.loads(text)
    assert t["sweep"]["method"] == "morris"
    assert t["sweep"]["samples"] == 8
    assert t["sweep"]["levels"] == 6
    assert t["sweep"]["bootstrap"] == 1000
    assert "# r (P + 1) = 8 x 3 evaluations" in text
    assert "# 24 samples in the plan" in text


@pytest.mark.parametrize("method", ["monte_carlo", "sobol_sequence"])
def test_show_states_the_monte_carlo_draws(tmp_path, method):
    study = tmp_path / "mc.toml"
    study.write_text(f'[sweep]\nmethod = "{method}"\nsamples = 40\n[[sweep.parameter]]\n'
                     'path = "model.support_A.k_r_y"\ndistribution = "uniform"\ntolerance = "± 5 %"\n')
    text = show(study)
    t = tomllib.loads(text)
    assert t["sweep"]["method"] == method
    assert t["sweep"]["samples"] == 40
    assert "uniform 182.78 .. 202.02 (192.4 ± 5 %)" in text


def test_show_lists_a_nested_design(tmp_path):
    """buckle show: the outer grid as [[sweep.outer]] with its resolved values, the inner
    distributions, the inner samples and the plan size (outer points x inner samples); the
    output is TOML that reads back."""
    study = tmp_path / "nested.toml"
    study.write_text('[sweep]\nmethod = "nested"\nsamples = 40\n'
                     '[[sweep.outer]]\npath = "controller.highpass_cutoff_Hz"\nlinspace = [100.0, 300.0, 3]\n'
                     '[[sweep.parameter]]\npath = "model.support_A.k_r_y"\ndistribution = "uniform"\n'
                     'tolerance = "± 5 %"\n')
    text = show(study)
    t = tomllib.loads(text)
    assert t["sweep"]["method"] == "nested"
    assert t["sweep"]["samples"] == 40
    assert t["sweep"]["outer"] == [{"path": "controller.highpass_cutoff_Hz", "values": [100.0, 200.0, 300.0]}]
    assert t["sweep"]["parameter"][0]["path"] == "model.support_A.k_r_y"
    assert "uniform 182.78 .. 202.02 (192.4 ± 5 %)" in text
    assert "# 3 outer points x 40 inner samples\n# 120 samples in the plan\n" in text
    dry = subprocess.run([_buckle(), "run", str(study), "--dry-run"], capture_output=True, text=True, timeout=60)
    assert dry.returncode == 0, dry.stderr
    assert "method     nested, 120 samples (3 outer points x 40 inner samples)\n" in dry.stdout
    assert "outer      controller.highpass_cutoff_Hz [Hz]: 3 values 100 .. 300\n" in dry.stdout


def test_show_states_the_saltelli_design(tmp_path):
    study = tmp_path / "sobol.toml"
    study.write_text('[sweep]\nmethod = "sobol"\nsamples = 32\nbootstrap = 7\n[[sweep.parameter]]\n'
                     'path = "model.support_A.k_r_y"\ntolerance = "± 5 %"\n[[sweep.parameter]]\n'
                     'path = "imperfection.force_N"\ntolerance = "± 5 %"\n')
    text = show(study)
    t = tomllib.loads(text)
    assert t["sweep"]["method"] == "sobol"
    assert t["sweep"]["samples"] == 32
    assert t["sweep"]["bootstrap"] == 7
    assert "# Saltelli design: N (P + 2) = 32 x 4 evaluations" in text
    assert "# 128 samples in the plan" in text
