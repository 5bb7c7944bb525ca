#!/usr/bin/env python3
"""Helpers of scripts/results.sh (Python 3 standard library only).

  results_summary.py keep-compare WORK_DIR OUT_DIR   compare.csv with run_dir relative, each run's summary.json,
                                                     the figures compare drew
  results_summary.py keep-physics IN.json OUT.json   export-sumo --json without the temporary paths
  results_summary.py keep-l2 IN.json OUT.json        synth-l2 --json with the plot path relative
  results_summary.py readme RESULTS_DIR              results/README.md on stdout
"""
import csv
import datetime
import glob
import io
import json
import math
import os
import platform
import shutil
import subprocess
import sys

# The compare runs in the order results.sh makes them, with a title each.
COMPARES = [
    ("terminal-flow", "terminal (node view, the default scenario; calibrated, early unloading refused), flow plant"),
    ("terminal-sumo", "terminal, SUMO plant"),
    ("ch2-integrated-flow", "ch2-integrated (node view), flow plant"),
    ("ch2-integrated-sumo", "ch2-integrated (node view), SUMO plant"),
    ("ch4-robust-flow", "ch4-robust (link view), flow plant, nominal demand and disturbances I–VII"),
    ("ch4-robust-sumo", "ch4-robust (link view), SUMO plant, nominal demand"),
    ("ch3-single-od-flow", "ch3-single-od (vertical view), flow plant"),
    ("ch2-integrated-calibrated-flow", "ch2-integrated-calibrated (calibrated from SUMO, docs/calibration.md), "
     "flow plant"),
    ("ch2-integrated-calibrated-sumo", "ch2-integrated-calibrated, SUMO plant"),
    ("ch4-robust-calibrated-flow", "ch4-robust-calibrated, flow plant, nominal demand"),
    ("ch4-robust-calibrated-sumo", "ch4-robust-calibrated, SUMO plant, nominal demand"),
]


def keep_compare(work, out):
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(work, "compare.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    run_dir = header.index("run_dir")
    for row in body:
        name = os.path.basename(os.path.normpath(row[run_dir]))
        os.makedirs(os.path.join(out, "runs", name), exist_ok=True)
        shutil.copy(os.path.join(work, name, "summary.json"), os.path.join(out, "runs", name, "summary.json"))
        row[run_dir] = "runs/" + name
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows([header] + body)
    with open(os.path.join(out, "compare.csv"), "w") as f:
        f.write(buf.getvalue())
    for png in glob.glob(os.path.join(work, "*.png")):
        shutil.copy(png, out)


def keep_physics(src, dst):
    with open(src) as f:
        d = json.load(f)
    d["files"] = [os.path.basename(p) for p in d.get("files", [])]
    if isinstance(d.get("config"), str):
        d["config"] = os.path.basename(d["config"])
    with open(dst, "w") as f:
        json.dump(d, f, indent=1, sort_keys=True)
        f.write("\n")


def keep_l2(src, dst):
    with open(src) as f:
        d = json.load(f)
    if d.get("plot"):
        d["plot"] = os.path.basename(d["plot"])
    with open(dst, "w") as f:
        json.dump(d, f, indent=1, sort_keys=True)
        f.write("\n")


# ---- README.md ----------------------------------------------------------------------------------------------


def fmt(x, digits=4):
    """A number for a table: integers as such, others with `digits` significant digits; None as –."""
    if x is None or x == "":
        return "–"
    if isinstance(x, str):
        try:
            x = float(x)
        except ValueError:
            return x
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int) or (isinstance(x, float) and x.is_integer() and abs(x) < 1e9):
        return str(int(x))
    if isinstance(x, float) and (math.isnan(x) or math.isinf(x)):
        return str(x)
    return f"{x:.{digits}g}"


def count(x):
    """Bags or carts: whole numbers as such, fractions (flow plant) to two decimals, round-off as 0."""
    if x is None or x == "":
        return "–"
    x = float(x)
    if abs(x - round(x)) < 0.005:
        return str(int(round(x)))
    return f"{x:.2f}"


def small(x, digits=4):
    """A deviation or norm: values below 1e-9 (round-off) as 0."""
    if isinstance(x, (int, float)) and not isinstance(x, bool) and abs(x) < 1e-9:
        return "0"
    return fmt(x, digits)


def pct(x):
    return "–" if x is None or x == "" else f"{100 * float(x):.1f} %"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def run(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def machine():
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return os.cpu_count(), cpu or platform.processor() or "unknown"


def commit():
    head = run(["git", "rev-parse", "--short=12", "HEAD"])
    subject = run(["git", "log", "-1", "--format=%s"])
    # Changes outside results/ mean the figures do not belong to the commit alone.
    dirty = run(["git", "status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results"])
    return head or "unknown", subject, bool(dirty)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def compare_section(results, name, title):
    path = os.path.join(results, name, "compare.csv")
    if not os.path.exists(path):
        return f"### {title}\n\nnot run ({name}/compare.csv is missing)\n"
    rows = read_csv(path)
    sumo = any(r["plant"] == "sumo" for r in rows)
    header = ["controller", "N_p", "disturbance", "on time", "early", "late", "undelivered", "delivered / total",
              "loss", "fallbacks", "closed-loop cost", "solve ms (median)"]
    if sumo:
        header += ["collisions / teleports / refused", "gridlock"]
    body = []
    for r in rows:
        with open(os.path.join(results, name, r["run_dir"], "summary.json")) as f:
            k = json.load(f)["kpi"]
        line = [r["controller"], r["horizon"] or "–", r["disturbance"], pct(r["on_time_share"]),
                count(k["bags_early"]), count(k["bags_late"]), count(k["bags_undelivered"]),
                f"{count(k['bags_delivered'])} / {count(k['bags_total'])}", pct(r["loss_share"]), r["fallbacks"],
                fmt(r["closed_loop_cost"], 6), fmt(r["controller_ms_median"], 3)]
        if sumo:
            line += [f"{k['collisions']} / {k['teleports']} / {k['route_changes_refused']}",
                     f"{k['gridlock_t_s']:.0f} s" if k["gridlock"] else "no"]
        body.append(line)
    parts = [f"### {title}", "", f"[`{name}/compare.csv`]({name}/compare.csv), printed table: "
             f"[`{name}/compare.txt`]({name}/compare.txt), each run's summary under `{name}/runs/`.", "",
             table(header, body)]
    for png in sorted(glob.glob(os.path.join(results, name, "*.png"))):
        base = os.path.basename(png)
        parts += ["", f"Figure: [`{name}/{base}`]({name}/{base}) (the thesis' Fig. 4.65 layout)."]
    return "\n".join(parts) + "\n"


def two_level_section(results):
    path = os.path.join(results, "ch3-single-od-two-level-study", "study.json")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        s = json.load(f)
    syn = s.get("synthesis", {})
    rows = [["1", r["controller"], small(r["l2_origin_deviation"]), small(r["linf_origin_deviation"]),
             small(r["l2_all_queues_deviation"]), small(r["gamma_achieved"]), pct(r.get("on_time_share")),
             fmt(r.get("closed_loop_cost"), 6)] for r in s.get("runs", [])]
    every = s.get("mpc_every_steps")
    if every:
        rows += [[str(every["m"]), r["controller"], small(r["l2_origin_deviation"]),
                  small(r["linf_origin_deviation"]), small(r["l2_all_queues_deviation"]), small(r["gamma_achieved"]),
                  "–", "–"] for r in every["runs"]]
    return "\n".join([
        "## Two-level control (ch3-single-od, `bagflow two-level-study`)", "",
        f"Perturbation energy Σ d̃² = {fmt(s.get('disturbance_energy'))}; synthesis {syn.get('form')}, "
        f"c_γ = {fmt(syn.get('c_gamma'))}: γ promised {fmt(syn.get('gamma_promised'))}, "
        f"λ = {fmt(syn.get('lambda'))}; two-level without perturbation deviates by at most "
        f"{small(s.get('two_level_nominal_max_deviation'))} carts. Files: "
        "[`ch3-single-od-two-level-study/`](ch3-single-od-two-level-study/).", "",
        table(["MPC every (steps)", "controller", "L2 dev. origin", "L∞ dev. origin", "L2 dev. all queues",
               "γ achieved", "on time", "cost (3.12)"], rows), ""])


def travel_time_section(results):
    parts = []
    for scenario in ("ch2-integrated", "ch4-robust"):
        path = os.path.join(results, f"{scenario}-travel-time", "travel_time.csv")
        if not os.path.exists(path):
            continue
        rows = [r for r in read_csv(path) if r["track"] == "" and r["bin"] == ""]
        body = [[r["group"], r["model"], r["traversals"], fmt(r["measured_mean_s"]), fmt(r["predicted_mean_s"]),
                 fmt(r["mae_s"]), fmt(r["rmse_s"]), fmt(r["bias_s"])] for r in rows]
        parts += [f"### {scenario}", "",
                  f"All occupancy bins together; per bin and per track: "
                  f"[`{scenario}-travel-time/travel_time.csv`]({scenario}-travel-time/travel_time.csv).", "",
                  table(["group", "model", "traversals", "measured mean s", "predicted mean s", "MAE s", "RMSE s",
                         "bias s"], body), ""]
    if not parts:
        return ""
    return "\n".join(["## Travel times on SUMO (`bagflow travel-time --experiment ramp`, static routing)", ""]
                     + parts)


def jam_travel_time_section(results):
    path = os.path.join(results, "travel-time", "ch4-robust-travel_time.txt")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        text = f.read().rstrip()
    return "\n".join([
        "## Travel time up to jam on SUMO (`bagflow travel-time`, jam experiment, ch4-robust)", "",
        "Written by `scripts/travel-time.sh` (docs/travel-time.md); the fit, the per-bin CSV and the fundamental "
        "diagram: [`travel-time/`](travel-time/).", "", "```", text, "```", ""])


def stress_section(results):
    rows = []
    for name in sorted(os.listdir(results)):
        if name.startswith("stress-") and name.endswith("-capacity.csv"):
            for r in read_csv(os.path.join(results, name)):
                rows.append([r["scenario"], r["plant"], r["controller"], pct(r["reference_on_time_share"]),
                             r["capacity_demand_factor"] or "none", small(r["capacity_interpolated"]) if
                             r["capacity_interpolated"] else "–", fmt(r["saturation_throughput_bags_per_h"]),
                             r["saturation_demand_factor"], r["fleet_95"] or "–"])
    if not rows:
        return ""
    return "\n".join([
        "## Capacity curves (`bagflow stress`)", "",
        "Written by `scripts/stress-results.sh` (docs/stress.md), not by results.sh (hours of SUMO runs); the "
        "points: `stress-<scenario>-<plant>-points.csv`. Capacity: the demand factor at which the on-time share "
        "first drops below 95 % of its value at the first factor.", "",
        table(["scenario", "plant", "controller", "on time at first factor", "capacity factor", "interpolated",
               "saturation bags/h", "at factor", "fleet for 95 %"], rows), ""])


def ch4_stress_section(results):
    parts = []
    for plant in ("flow", "sumo"):
        path = os.path.join(results, "ch4-stress", f"compare-{plant}.txt")
        if os.path.exists(path):
            with open(path) as f:
                parts += [f"### {plant}", "", "```", f.read().rstrip(), "```", ""]
    if not parts:
        return ""
    return "\n".join([
        "## ch4-stress (`scenarios/ch4-stress.yaml`, Table 4.61 comparison)", "",
        "Written by `scripts/ch4-stress.sh` (the rule that chose its factor: "
        "[`ch4-stress/rule.txt`](ch4-stress/rule.txt)).", ""] + parts)


def text_blocks(results, pattern, text_file):
    """(name, text) of every directory of results/ matching `pattern` that holds `text_file`, by name."""
    blocks = []
    for d in sorted(glob.glob(os.path.join(results, pattern))):
        path = os.path.join(d, text_file)
        if os.path.isdir(d) and os.path.exists(path):
            with open(path) as f:
                blocks.append((os.path.basename(d), f.read().rstrip()))
    return blocks


def diagnose_section(results):
    parts = []
    for name, text in text_blocks(results, "diagnose-*", "diagnose.txt"):
        parts += [f"### {name}", "", f"Files: [`{name}/`]({name}/).", "", "```", text, "```", ""]
    if not parts:
        return ""
    return "\n".join(["## Prediction diagnostics (`bagflow diagnose`, docs/diagnostics.md)", ""] + parts)


def calibration_section(results):
    files = sorted(glob.glob(os.path.join(results, "calibration-*.txt")))
    if not files:
        return ""
    parts = ["## Calibration from SUMO (`bagflow calibrate`, written by `scripts/calibrate.sh`)", "",
             "Model (the scenario's own parameters) against what SUMO measures on its layout; the calibrated "
             "variants' closed loops are the `*-calibrated` tables above (docs/calibration.md).", ""]
    for path in files:
        base = os.path.basename(path)
        parts.append(f"- [`{base}`]({base})")
    return "\n".join(parts) + "\n"


def monte_carlo_section(results):
    parts = []
    blocks = text_blocks(results, "ch4-monte-carlo*", "aggregate.txt") + \
        text_blocks(results, "terminal-load*", "aggregate.txt")
    for name, text in blocks:
        parts += [f"## Sweep `{name}` (`bagflow sweep`, docs/sweeps.md)", "",
                  f"How it was made: [`{name}/README.md`]({name}/README.md); per run: "
                  f"[`{name}/sweep.csv`]({name}/sweep.csv).", "", "```", text, "```", ""]
    return "\n".join(parts)


def physics_section(results):
    body = []
    for path in sorted(glob.glob(os.path.join(results, "physics", "*.json"))):
        with open(path) as f:
            d = json.load(f)
        u_max = next((t["model_u_max_carts_per_s"] for t in d.get("tracks", [])
                      if t.get("model_u_max_carts_per_s") is not None), None)
        for fl in d.get("flows", []):
            body.append([d["scenario"], fmt(fl["speed_mps"]), fmt(fl["saturation_from_standing_carts_per_s"]),
                         fmt(fl["free_flow_carts_per_s"]), fmt(fl["krauss_bound_carts_per_s"]),
                         fmt(fl["jam_spacing_bound_carts_per_s"]), fmt(u_max)])
    if not body:
        return ""
    return "\n".join([
        "## SUMO lane physics (`bagflow export-sumo --json`)", "",
        "Flows a single SUMO lane carries, carts/s (docs/sumo-export.md, \"Physics report\"); per track: "
        "[`physics/`](physics/).", "",
        table(["scenario", "speed m/s", "from standing", "free platoon", "Krauss bound", "v / (length + gap)",
               "model u_max"], body), ""])


def l2_section(results):
    path = os.path.join(results, "l2-4x4", "sweep.json")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        d = json.load(f)
    body = [[fmt(p.get("c_gamma")), fmt(p.get("gamma"), 6), fmt(p.get("lambda"), 6),
             fmt(p.get("semi_major_axis_bound"), 6), fmt(p.get("semi_major_axis"), 6),
             fmt(p.get("bounded_real_holds"))] for p in d.get("sweep", [])]
    return "\n".join([
        "## L2 trade-off on the 4×4 example (`bagflow synth-l2 --sweep-c-gamma 0.1:100`, Fig. 3.3)", "",
        "Soft form (3.33); matrices in `tests/data/l2-4x4/`; plot [`l2-4x4/tradeoff.png`](l2-4x4/tradeoff.png).",
        "", table(["c_γ", "γ", "λ", "bound √λ", "semi-major axis", "(3.16) holds"], body), ""])


def synth_feedback_section(results):
    path = os.path.join(results, "ch4-robust-synth-feedback.txt")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        text = f.read().rstrip()
    return "\n".join(["## Feedback synthesis on ch4-robust (`bagflow synth-feedback --y2-zero --terminal`)", "",
                      "```", text, "```", ""])


def bench_section(results):
    path = os.path.join(results, "bench.jsonl")
    if not os.path.exists(path):
        return ""
    body = []
    with open(path) as f:
        for line in f:
            if not line.strip():
                continue
            b = json.loads(line)
            if "skipped" in b:
                body.append([f"`{b['bench']}`", "skipped", "", b["skipped"]])
                continue
            details = {k: v for k, v in b.get("details", {}).items() if k != "machine"}
            shown = ", ".join(f"{k} {fmt(v)}" for k, v in details.items()
                              if isinstance(v, (int, float, bool)) or (isinstance(v, str) and len(v) < 40))
            body.append([f"`{b['bench']}`", fmt(b["value"]), b["unit"], shown])
    return "\n".join([
        "## Benchmarks (`bagflow-bench --json`, every bench)", "",
        "What each measures: docs/bench-sumo.md (SUMO), docs/tube-mpc.md, docs/nlp-mpc.md, docs/lp-mpc.md. Raw "
        "lines: [`bench.jsonl`](bench.jsonl).", "",
        table(["bench", "value", "unit", "details"], body), ""])


def readme(results):
    nproc, cpu = machine()
    head, subject, dirty = commit()
    sumo = run(["sumo", "--version"]).splitlines()
    sumo = sumo[0] if sumo else "unknown"
    timings = {}
    tpath = os.path.join(results, "timings.tsv")
    if os.path.exists(tpath):
        with open(tpath) as f:
            next(f, None)
            for line in f:
                name, _, wall = line.rstrip("\n").partition("\t")
                timings[name] = wall
    load = ""
    lpath = os.path.join(results, "loadavg-at-start.txt")
    if os.path.exists(lpath):
        with open(lpath) as f:
            load = " ".join(f.read().split()[:3])
    total = timings.get("total")
    out = [
        "# Results",
        "",
        "Generated by `bash scripts/results.sh`; do not edit by hand — rerun the script. The docs describe the "
        "design (start with [`docs/design.md`](../docs/design.md)); the figures live here.",
        "",
        f"- bagflow commit: `{head}` ({subject[:80] + ('…' if len(subject) > 80 else '')})"
        + (", with uncommitted changes outside results/" if dirty else ""),
        f"- generated: {datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')}",
        f"- machine: {nproc} cores (nproc), CPU \"{cpu}\"; load average at start {load or 'unknown'}",
        f"- {sumo}",
        (f"- results.sh took {total} s (per step: [`timings.tsv`](timings.tsv))" if total
         else "- results.sh timings: [`timings.tsv`](timings.tsv)"),
        "",
        "Shares are of `bags_total`; loss = (late + undelivered) / total (docs/design.md, \"KPIs\"). Counts are "
        "real numbers on the flow plant. Solve times are wall-clock and depend on the machine's load.",
        "",
        "## Closed loop on the reference scenarios (`bagflow compare`)",
        "",
    ]
    for name, title in COMPARES:
        out.append(compare_section(results, name, title))
    for section in (two_level_section, travel_time_section, jam_travel_time_section, stress_section,
                    ch4_stress_section, diagnose_section, calibration_section, monte_carlo_section, physics_section, synth_feedback_section, l2_section,
                    bench_section):
        text = section(results)
        if text:
            out.append(text)
    sys.stdout.write("\n".join(out).rstrip() + "\n")


def main(argv):
    if len(argv) == 3 and argv[0] == "keep-compare":
        keep_compare(argv[1], argv[2])
    elif len(argv) == 3 and argv[0] == "keep-physics":
        keep_physics(argv[1], argv[2])
    elif len(argv) == 3 and argv[0] == "keep-l2":
        keep_l2(argv[1], argv[2])
    elif len(argv) == 2 and argv[0] == "readme":
        readme(argv[1])
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
