#!/usr/bin/env python3
"""The README's table of study-file keys, regenerated from the engine.

Replaces what stands between the README's two marker lines

    <!-- BEGIN study keys ... -->
    <!-- END study keys -->

by the output of `buckle show --keys-markdown` (every key of the field lists that the study
reader uses, with its default, unit and description). With --check nothing is written: exit 0
if the README's table equals the generated one, else a unified diff and exit 1
(tests/scripts/test_readme_keys.py runs that). Standard library only.

    scripts/readme_keys.py [--buckle build/bin/buckle] [--readme README.md] [--check]
"""
import argparse
import difflib
import os
import subprocess
import sys

BEGIN = "<!-- BEGIN study keys"
END = "<!-- END study keys -->"


def generated_table(buckle):
    r = subprocess.run([buckle, "show", "--keys-markdown"], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise RuntimeError(f"{buckle} show --keys-markdown: exit code {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def split_readme(text, readme):
    """(before and the BEGIN line, the table, the END line and after); SystemExit if the
    markers are not there exactly once each, in order."""
    lines = text.splitlines(keepends=True)
    begins = [i for i, line in enumerate(lines) if line.startswith(BEGIN)]
    ends = [i for i, line in enumerate(lines) if line.rstrip("\n") == END]
    if len(begins) != 1 or len(ends) != 1 or ends[0] < begins[0]:
        raise SystemExit(f"readme_keys.py: {readme}: needs one line starting with '{BEGIN}' and, after it, "
                         f"one line '{END}' (found {len(begins)} and {len(ends)})")
    b, e = begins[0], ends[0]
    return "".join(lines[: b + 1]), "".join(lines[b + 1: e]), "".join(lines[e:])


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--buckle", default=os.path.join(root, "build", "bin", "buckle"))
    p.add_argument("--readme", default=os.path.join(root, "README.md"))
    p.add_argument("--check", action="store_true", help="only compare; exit 1 with a diff if they differ")
    a = p.parse_args()
    if not os.access(a.buckle, os.X_OK):
        sys.exit(f"readme_keys.py: no buckle binary at {a.buckle} (build it, or pass --buckle)")
    with open(a.readme, encoding="utf-8") as f:
        text = f.read()
    before, table, after = split_readme(text, a.readme)
    wanted = generated_table(a.buckle)
    if a.check:
        if table == wanted:
            return 0
        sys.stdout.writelines(difflib.unified_diff(table.splitlines(keepends=True), wanted.splitlines(keepends=True),
                                                   f"{a.readme} (study keys)", "buckle show --keys-markdown"))
        print(f"readme_keys.py: the study-key table of {a.readme} differs from the engine's; "
              f"regenerate it with scripts/readme_keys.py --buckle {a.buckle}")
        return 1
    if table != wanted:
        with open(a.readme, "w", encoding="utf-8") as f:
            f.write(before + wanted + after)
    return 0


if __name__ == "__main__":
    sys.exit(main())
