#!/usr/bin/env python3
"""Runs the bad inputs of the reliability campaign (docs/testing.md, "Bad input") through the bagflow CLI
and prints a markdown table: the input, the exit code, the message's first line. Each row is a fresh copy of
a shipped scenario with one change (a text replacement, or a --set), or a bad command line. The regression
tests are tests/network/reliability_test.cc and the CLI tests; this table is for reading, not checking.

Usage: python3 scripts/bad_input_table.py [BAGFLOW]   (default build/apps/bagflow; about 10 s)
"""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CH2 = os.path.join(ROOT, "scenarios", "ch2-integrated.yaml")
CH3 = os.path.join(ROOT, "scenarios", "ch3-single-od.yaml")
CH4 = os.path.join(ROOT, "scenarios", "ch4-robust.yaml")

# (what, base scenario, text to replace or None to append, replacement or None, --set arguments)
FILE_CASES = [
    ("demand rate 1e200 bags/s", CH2, None, None, ["--set", "demand.rates.0.bags_per_s=1e200"]),
    ("weight alpha1 = 1e300", CH2, None, None, ["--set", "controller.weights.alpha1=1e300"]),
    ("junction x_m: .inf", CH2, 'x_m: 0, y_m: 15}', 'x_m: .inf, y_m: 15}', []),
    ("junction y_m: .nan", CH2, 'x_m: 15, y_m: 15}', 'x_m: 15, y_m: .nan}', []),
    ("a track of 1e9 m", CH2, None, None, ["--set", "tracks.2-3.length_m=1e9"]),
    ("a track of 5e9 m", CH2, None, None, ["--set", "tracks.2-3.length_m=5e9"]),
    ("station time 1e10 s", CH2, None, None, ["--set", "stations.L1.load_time_s=1e10"]),
    ("dt_s: 1e-10", CH2, "dt_s: 0.5", "dt_s: 1e-10", []),
    ("dt_s: 1e38", CH2, "dt_s: 0.5", "dt_s: 1e38", []),
    ("dt_s: .inf", CH2, "dt_s: 0.5", "dt_s: .inf", []),
    ("duplicate key dt_s", CH2, "dt_s: 0.5", "dt_s: 0.5\n  dt_s: -1", []),
    ("a second, invalid YAML document", CH2, None, "\n---\nview: [\n", []),
    ("a second, valid YAML document", CH2, None, "\n---\nname: x\n", []),
    ("node-view weight s0 = -1000", CH2, None, None, ["--set", "controller.weights.s0=-1000"]),
    ("gap_m: 1.8e19", CH2, "gap_m: 0.1 ", "gap_m: 1.8e19 ", []),
    ("accel_mps2: 1e308", CH2, "accel_mps2: 2.5", "accel_mps2: 1e308", []),
    ("a track closure in the vertical view", CH3, None,
     "\nfaults: [{kind: track_closure, target: '1', start_s: 1, end_s: 2}]\n", []),
    ("tiny u_max (link view)", CH4, None, None, ["--set", "controller.u_max_carts_per_min=6e-11"]),
    ("a 100-KB station id", CH2, None, None, ["--set", "stations.L1.id=" + "x" * 100000]),
]

CLI_CASES = [
    ("run --horizon 100000", ["run", CH2, "--controller", "lp", "--plant", "flow", "--horizon", "100000"]),
    ("run --horizon 0", ["run", CH2, "--controller", "lp", "--plant", "flow", "--horizon", "0"]),
    ("run --ilp-iterations 0", ["run", CH2, "--controller", "ilp", "--plant", "flow", "--ilp-iterations", "0"]),
    ("compare --controllers ''", ["compare", CH2, "--plant", "flow", "--controllers", ""]),
    ("run --out ''", ["run", CH2, "--plant", "flow", "--out", ""]),
    ("run --seed -1", ["run", CH2, "--plant", "flow", "--seed", "-1"]),
    ("run --seed abc", ["run", CH2, "--plant", "flow", "--seed", "abc"]),
]


def first_line(text):
    for line in text.splitlines():
        if line.strip():
            return line.strip()
    return ""


def cell(text, width=160):
    text = text.replace("|", "\\|")
    return text if len(text) <= width else text[:width] + "…"


def run(bagflow, args, cwd):
    p = subprocess.run([bagflow] + args, cwd=cwd, capture_output=True, text=True, timeout=120)
    return p.returncode, first_line(p.stderr) or first_line(p.stdout)


def main(argv):
    bagflow = os.path.abspath(argv[0] if argv else os.path.join(ROOT, "build", "apps", "bagflow"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for what, base, old, new, extra in FILE_CASES:
            text = open(base).read()
            if new is not None:
                if old is None:
                    text += new
                else:
                    assert old in text, (what, old)
                    text = text.replace(old, new, 1)
            path = os.path.join(tmp, "bad.yaml")
            with open(path, "w") as f:
                f.write(text)
            # A scenario refers to files (a calibration, a manifest) relative to itself: keep them reachable.
            for name in os.listdir(os.path.dirname(base)):
                if not name.endswith(".yaml") and not os.path.exists(os.path.join(tmp, name)):
                    os.symlink(os.path.join(os.path.dirname(base), name), os.path.join(tmp, name))
            # `run --set` changes a field before validation; a file that validated would run on the flow plant.
            command = ["run", path, "--plant", "flow", "--controller", "static", "--out",
                       os.path.join(tmp, "run")] + extra if extra else ["validate", path]
            code, message = run(bagflow, command, tmp)
            rows.append((what, command[0] + (" --set" if extra else ""), code, message.replace(tmp + "/", "")))
        csv_dir = os.path.join(tmp, "a-directory.csv")
        os.mkdir(csv_dir)
        cli = CLI_CASES + [("synth-l2 with a 1e308 entry", None),
                           ("a directory given as a CSV", ["synth-l2", "--A", csv_dir, "--B1", csv_dir,
                                                           "--B2", csv_dir])]
        big = os.path.join(tmp, "big.csv")
        with open(big, "w") as f:
            f.write("1e308,0\n0,1\n")
        eye = os.path.join(tmp, "eye.csv")
        with open(eye, "w") as f:
            f.write("1,0\n0,1\n")
        for what, args in cli:
            if args is None:
                args = ["synth-l2", "--A", big, "--B1", eye, "--B2", eye]
            code, message = run(bagflow, args, tmp)
            rows.append((what, args[0], code, message.replace(tmp + "/", "")))
    print("| input | command | exit | message (first line) |")
    print("|---|---|---|---|")
    for what, command, code, message in rows:
        print(f"| {cell(what)} | `{command}` | {code} | {cell(message)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
