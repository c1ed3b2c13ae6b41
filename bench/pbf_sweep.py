#!/usr/bin/env python3
"""PBF defaults sweep (issue 13): substeps x iterations on four scenes.

For each point: `rill bench` on the 10k dam break (ms per frame, median, one
thread; compression and max density error at the end of 2 s), the surge
front of `dam-break.json` against Martin & Moyce (1952) at T = 1.19 and 2.0,
and whether two tanks at rest settle (max speed over the last second below
1e-3 sqrt(gH), the validation test's limit): `hydrostatic.json` (20 layers)
and the deep tank of `regression_pbf_deep_tank_boils.rs` (71 layers, the
app's tank at 10,000 particles). Needs `cargo build --release -p rill-cli`
first. Writes bench/pbf-sweep.csv, or with --projection (every scene with
`solver.coarse_projection` on) bench/pbf-sweep-projection.csv.

    python3 bench/pbf_sweep.py [--projection]
"""
import csv, json, math, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RILL = os.environ.get("RILL", os.path.join(ROOT, "target", "release", "rill"))
SUBSTEPS = [1, 2, 3, 4]
ITERATIONS = [2, 3, 4, 6]
# Martin & Moyce (1952), column height 2a: Z = x/a at T = t sqrt(2g/a).
MM = {1.19: 1.44, 2.0: 2.33 + (2.0 - 1.98) / (2.20 - 1.98) * (2.56 - 2.33)}


PROJECTION = "--projection" in sys.argv[1:]
# The deep tank of regression_pbf_deep_tank_boils.rs: 85 spacings wide.
DX = 0.0035
DEEP_TANK = {
    "name": "deep tank, 71 layers",
    "fluid": {"spacing": DX},
    "gravity_ramp": 1.0,
    "duration": 4.0,
    "containers": [{"outline": [[0, 0], [85 * DX, 0], [85 * DX, 0.4], [0, 0.4]]}],
    "blocks": [{"min": [0, 0], "max": [85 * DX, 0.25]}],
}


def scene(name, substeps, iterations, tmp):
    s = DEEP_TANK.copy() if name == "deep" else json.load(open(os.path.join(ROOT, "scenes", name)))
    s["solver"] = {"method": "pbf", "substeps": substeps, "iterations": iterations,
                   "coarse_projection": PROJECTION}
    path = os.path.join(tmp, f"{substeps}-{iterations}-{name}")
    json.dump(s, open(path, "w"))
    return path, s


def rows(path):
    return list(csv.DictReader(open(path)))


def interpolate(series, t):
    for (t0, v0), (t1, v1) in zip(series, series[1:]):
        if t0 <= t <= t1:
            return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    raise ValueError(f"t = {t} outside the run")


def point(s, it, tmp):
    out = {"substeps": s, "iterations": it}
    path, _ = scene("bench-dam-break.json", s, it, tmp)
    bench_csv = os.path.join(tmp, "bench.csv")
    subprocess.run([RILL, "bench", "--scene", path, "--particles", "10000", "--solvers", "pbf",
                    "--threads", "1", "--seconds", "2", "--out", bench_csv],
                   check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    b = rows(bench_csv)[0]
    out["ms_per_frame_10k"] = float(b["ms_per_frame_median"])
    out["compression_10k"] = float(b["compression_neighbour_ratio"])
    out["max_density_error_10k"] = float(b["max_density_error"])
    path, d = scene("dam-break.json", s, it, tmp)
    run_csv = os.path.join(tmp, "run.csv")
    subprocess.run([RILL, "run", path, "--duration", "0.5", "-q", "--threads", "1", "-o", run_csv],
                   check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    r = rows(run_csv)
    a = d["blocks"][0]["max"][0] - d["blocks"][0]["min"][0]
    g = 9.81
    front = [(0.0, a)] + [(float(x["time_s"]), float(x["surge_front_m"])) for x in r]
    for T, z in MM.items():
        zs = interpolate(front, T / math.sqrt(2 * g / a)) / a
        out[f"front_error_T{T}"] = (zs - z) / z
    for name, key in [("hydrostatic.json", "rest"), ("deep", "deep")]:
        path, d = scene(name, s, it, tmp)
        subprocess.run([RILL, "run", path, "-q", "--threads", "1", "-o", run_csv],
                       check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
        r = rows(run_csv)
        t_end = float(r[-1]["time_s"])
        last = [x for x in r if float(x["time_s"]) > t_end - 1.0]
        vmax = max(float(x["max_speed_m_per_s"]) for x in last)
        height = d["blocks"][0]["max"][1] - d["blocks"][0]["min"][1]
        out[f"{key}_substeps"] = max(int(x["substeps"]) for x in r)
        out[f"{key}_max_speed"] = vmax
        out[f"{key}_mean_density_error"] = max(float(x["mean_density_error"]) for x in last)
        out[f"{key}_settles"] = vmax < 1e-3 * math.sqrt(g * height)
    return out


def main():
    if not os.path.exists(RILL):
        sys.exit("build first: cargo build --release -p rill-cli")
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for s in SUBSTEPS:
            for it in ITERATIONS:
                p = point(s, it, tmp)
                print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                                for k, v in p.items()), flush=True)
                results.append(p)
    out = os.path.join(ROOT, "bench", "pbf-sweep-projection.csv" if PROJECTION else "pbf-sweep.csv")
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0].keys()))
        w.writeheader()
        w.writerows(results)
    print("wrote", out)


if __name__ == "__main__":
    main()
