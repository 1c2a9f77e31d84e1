#!/usr/bin/env python3
"""`caligo qtg` as a user runs it, against hand calculations and the Part 60 tolerances.
    qtg_session.py CALIGO vgs|layered|features|report|matrix|errors"""
import json
import math
import os
import subprocess
import sys
import tempfile

caligo, case = sys.argv[1], sys.argv[2]
failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    failures += not ok


def run(*args, code=0):
    """code None: any exit status but a crash or a usage error."""
    p = subprocess.run([caligo, *args], capture_output=True, text=True)
    if (code is None and p.returncode not in (0, 1)) or (code is not None and p.returncode != code):
        print(p.stdout, p.stderr)
        check(False, f"{' '.join(args)}: exit {p.returncode}, wanted {code}")
    return p


def run_json(*args, code=0):
    return json.loads(run(*args, "--json", code=code).stdout)


if case == "vgs":
    # Part 60 App. A: VGS at 100 ft wheel height, RVR 1000 and 1200 ft, day and night. In a
    # homogeneous fog the computed far end is where the slant range is the RVR:
    # sqrt(RVR^2 - h_eye^2) ahead of the eye; the near end h_eye / tan(cut-off - pitch).
    for rvr_ft in (1000, 1200):
        for light, background in (("night", "1e-3cd/m2"), ("day", "1000cd/m2")):
            d = run_json("qtg", "vgs", "--rvr", f"{rvr_ft}ft", "--background", background)
            h = d["position"]["eye_height_m"]
            rvr = rvr_ft * 0.3048
            far = math.sqrt(rvr * rvr - h * h)
            near = h / math.tan(math.radians(d["position"]["cutoff_depression_deg"]))
            name = f"{rvr_ft} ft {light}"
            check(abs(d["vgs_far_m"] - far) < 1e-6, f"{name}: far end {d['vgs_far_m']:.3f} m = "
                  f"sqrt(RVR^2 - h^2) = {far:.3f} m")
            check(abs(d["vgs_near_m"] - near) < 1e-6, f"{name}: near end {d['vgs_near_m']:.3f} m")
            check(d["lights_in_segment"] > 20, f"{name}: {d['lights_in_segment']} lights in the segment")
            for mode in ("raster", "calligraphic", "mixed"):
                m = d["modes"][mode]
                check(m["near_end_seen"] == m["near_end_lights"] > 0,
                      f"{name} {mode}: near end {m['near_end_seen']}/{m['near_end_lights']} seen")
                check(abs(m["far_end_seen_m"] - d["vgs_far_m"]) <= 0.2 * d["vgs_length_m"],
                      f"{name} {mode}: far end seen {m['far_end_seen_m']:.1f} m within 20 % of "
                      f"{d['vgs_length_m']:.1f} m of {d['vgs_far_m']:.1f} m")
                check(m["pass"], f"{name} {mode}: pass")
            check(d["pass"], f"{name}: pass")
elif case == "layered":
    # A 30 m ground-fog layer, RVR 600 ft on the runway: from 300 ft the segment's slant range
    # exceeds the RVR; the same RVR in homogeneous fog keeps it at the RVR.
    fog = ("--fog-top", "30m", "--fog-transition-depth", "12m")
    base = ("qtg", "vgs", "--rvr", "600ft", "--height", "300ft")
    # (the display's verdict at 300 ft is not this case's question: exit 0 or 1)
    layered = json.loads(
        subprocess.run([caligo, *base, *fog, "--json"], capture_output=True, text=True).stdout)
    homogeneous = json.loads(
        subprocess.run([caligo, *base, "--json"], capture_output=True, text=True).stdout)
    check(abs(homogeneous["far_slant_m"] - 182.88) < 1e-6,
          f"homogeneous: slant range {homogeneous['far_slant_m']:.3f} m = RVR 182.880 m")
    check(layered["far_slant_m"] > 1.5 * 182.88,
          f"30 m layer: slant range {layered['far_slant_m']:.1f} m > RVR 182.9 m")
    check(layered["conditions"]["fog"]["top_m"] == 30.0, "the layer in the conditions")
elif case == "features":
    d = run_json("qtg", "features", "--visibility", "5sm")
    check(d["pass"], "5 sm, night: every item passes")
    papi = {i["item"]: i for i in d["items"]}["2.b"]
    check(papi["applicable"] and papi["lights_in_scene"] == 8,  # 4 units, white and red sectors
      "2.b: the default airport's PAPI")
    for item in d["items"]:
        if not item["applicable"]:
            check(item["lights_in_scene"] == 0, f"{item['item']}: not applicable (none in the scene)")
            continue
        for mode, m in item["modes"].items():
            check(m["pass"], f"5 sm {item['item']} from {item['distance_m']:.0f} m, {mode}: seen")
    low = run_json("qtg", "features", "--visibility", "1sm", code=1)
    check(not low["pass"], "1 sm: the test fails (exit 1)")
    by_item = {i["item"]: i for i in low["items"]}
    for far_item in ("2.a", "2.d"):
        for mode, m in by_item[far_item]["modes"].items():
            check(not m["seen"], f"1 sm {far_item} from {by_item[far_item]['distance_m']:.0f} m, "
                  f"{mode}: not seen")
    # The paper's lesson: with the visibility as the RVR instrument treats it, the threshold and
    # TDZ lights still show from 2 sm at 1 sm visibility; as flight visibility they do not, and
    # at 5 sm every item still passes.
    check(all(m["seen"] for m in by_item["2.e"]["modes"].values()),
          "1 sm as MOR: 2.e from 2 sm still seen (bright lights past the visibility)")
    flight = run_json("qtg", "features", "--visibility", "5sm", "--visibility-mode", "flight")
    check(flight["pass"], "5 sm flight visibility: every item passes")
    check(abs(flight["conditions"]["coalesced_lights"] - 1.4887713) < 1e-6,
          f"5 sm: {flight['conditions']['coalesced_lights']:.4f} edge lights in one point source")
    low_flight = run_json("qtg", "features", "--visibility", "1sm", "--visibility-mode", "flight",
                          code=1)
    for item in low_flight["items"]:
        if item["applicable"]:
            check(not any(m["seen"] for m in item["modes"].values()),
                  f"1 sm flight visibility: {item['item']} from {item['distance_m']:.0f} m not seen")
elif case == "report":
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "vgs.html")
        d = run_json("qtg", "vgs", "--report", path)
        html = open(path, encoding="utf-8").read()
        check(d["report"] == path, "the report's path in the JSON")
        check(html.count("<svg") == 1 and "cut-off" in html and "glide slope" in html,
              "the side view: eye, cut-off line, glide slope")
        for mode in ("raster", "calligraphic", "mixed"):
            check(f"<tr><td>{mode}</td>" in html, f"the {mode} row")
        # One marker per light per mode row.
        check(html.count("<circle") == 1 + 3 * sum(1 for l in d["lights"] if l["ahead_m"] >= -0.1 * d["vgs_far_m"]),
              "a marker for every light in every mode")
elif case == "matrix":
    # A 200-case matrix (RVR x time of day x wheel height x visibility mode, on a small hybrid
    # display) run whole and in 4 shards: the merge of the shards, in any order, is the one run
    # byte for byte, lines and report.
    data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
    with tempfile.TemporaryDirectory() as tmp:
        matrix = os.path.join(tmp, "m.toml")
        with open(matrix, "w") as f:
            f.write('format = "caligo.qtg-matrix"\nversion = 1\ntest = "vgs"\n[axes]\n'
                    f'display = ["{os.path.join(data, "small_hybrid.toml")}"]\n'
                    'rvr = ["600ft", "800ft", "1000ft", "1200ft", "1600ft"]\n'
                    'background = ["1e-3cd/m2", "1cd/m2", "100cd/m2", "1000cd/m2"]\n'
                    'height = ["50ft", "100ft", "150ft", "200ft", "300ft"]\n'
                    'visibility_mode = ["rvr", "flight"]\n')
        one = os.path.join(tmp, "one.jsonl")
        p = run("qtg", "vgs", "--matrix", matrix, "--out", one, code=1)  # some cases fail
        lines = [json.loads(l) for l in open(one)]
        check(len(lines) == 200 and [l["case"] for l in lines] == list(range(200)),
              f"one run: {len(lines)} lines, cases 0..199 in order")
        check(p.stderr.count("caligo qtg vgs: case") == 200, "progress: a line a case")
        shards = []
        for i in range(1, 5):
            path = os.path.join(tmp, f"s{i}.jsonl")
            run("qtg", "vgs", "--matrix", matrix, "--shard", f"{i}/4", "--out", path, code=None)
            shards.append(path)
            n = sum(1 for _ in open(path))
            check(n == 50, f"shard {i}/4: {n} cases")
        reports = []
        for name, files in (("one", [one]), ("four", shards[::-1])):
            html = os.path.join(tmp, name + ".html")
            merged = os.path.join(tmp, name + "-merged.jsonl")
            run("qtg", "merge", *files, "--report", html, "--out", merged, code=None)
            reports.append((open(html, "rb").read(), open(merged, "rb").read()))
        check(reports[0] == reports[1], "the shards' merge is the one run: same report, same lines")
        check(reports[0][1] == open(one, "rb").read(), "merged lines = the one run's lines")
        summary = run_json("qtg", "merge", *shards, code=1)
        passed = sum(l["pass"] for l in lines)
        check(summary["cases"] == 200 and summary["passed"] == passed and 0 < passed < 200,
              f"summary: {summary['passed']} of {summary['cases']} pass")
        # Every case's own line is what a single run of its parameters prints.
        l = lines[37]
        q = l["parameters"]
        single = run_json("qtg", "vgs", "--display", q["display"], "--rvr", q["rvr"],
                          "--background", q["background"], "--height", q["height"],
                          "--visibility-mode", q["visibility_mode"], code=None)
        single.pop("lights")
        check(single == l["result"], f"case 37 = the single run of {q}")
        # Shards missing, twice, from another matrix.
        p = run("qtg", "merge", shards[0], shards[1], shards[3], code=2)
        check("50 of 200 cases missing (2, 6, 10" in p.stderr, p.stderr.strip())
        p = run("qtg", "merge", shards[0], shards[0], code=2)
        check("case 0 appears twice" in p.stderr, p.stderr.strip())
        other = os.path.join(tmp, "other.toml")
        with open(other, "w") as f:
            f.write('format = "caligo.qtg-matrix"\nversion = 1\ntest = "features"\n[axes]\n'
                    f'display = ["{os.path.join(data, "small_hybrid.toml")}"]\n'
                    'visibility = ["5sm", "1sm"]\nvisibility_mode = ["rvr", "flight"]\n')
        features = os.path.join(tmp, "features.jsonl")
        run("qtg", "features", "--matrix", other, "--out", features, code=1)
        check(sum(1 for _ in open(features)) == 4, "a features matrix: 4 cases")
        p = run("qtg", "merge", one, features, code=2)
        check("from another matrix" in p.stderr, p.stderr.strip())
        html = os.path.join(tmp, "features.html")
        run("qtg", "merge", features, "--report", html, code=1)
        check("items passed" in open(html).read(), "the features matrix's report")
        # Bad matrices and shards.
        bad = os.path.join(tmp, "bad.toml")
        with open(bad, "w") as f:
            f.write('format = "caligo.qtg-matrix"\nversion = 1\ntest = "vgs"\n[axes]\n'
                    'rvr = ["1200ft", "12"]\n')
        p = run("qtg", "vgs", "--matrix", bad, code=2)
        check(f"--matrix: {bad}:5: key 'rvr' value '12': '12' has no unit" in p.stderr,
              p.stderr.strip())
        p = run("qtg", "features", "--matrix", matrix, code=2)
        check("is a 'vgs' matrix; run it with caligo qtg vgs" in p.stderr, p.stderr.strip())
        p = run("qtg", "vgs", "--matrix", matrix, "--shard", "5/4", code=2)
        check("--shard: '5/4': the shard must lie in 1..N" in p.stderr, p.stderr.strip())
        garbage = os.path.join(tmp, "garbage.jsonl")
        with open(garbage, "w") as f:
            f.write('{"case": 0}\n')
        p = run("qtg", "merge", garbage, code=2)
        check(f"merge: {garbage}:1: not a caligo qtg line (no 'cases')" in p.stderr,
              p.stderr.strip())
elif case == "errors":
    with tempfile.TemporaryDirectory() as tmp:
        bad = os.path.join(tmp, "a.toml")
        with open(bad, "w") as f:
            f.write('format = "caligo.aircraft"\nversion = 1\n[eye]\nforward_m = 16\nup_m = "5"\n')
        p = run("qtg", "vgs", "--aircraft", bad, code=2)
        check(f"--aircraft: {bad}:5: key 'up_m' must be a number" in p.stderr, p.stderr.strip())
        p = run("qtg", "vgs", "--aircraft", os.path.join(tmp, "none.toml"), code=2)
        check("--aircraft:" in p.stderr and "cannot" in p.stderr, p.stderr.strip())
    p = run("qtg", "vgs", "--height", "0ft", code=2)
    check("--height: '0ft': a length must be greater than zero" in p.stderr, p.stderr.strip())
    p = run("qtg", "features", "--visibility", "5", code=2)
    check("--visibility: '5' has no unit" in p.stderr, p.stderr.strip())
    p = run("qtg", code=2)
    check("subcommand" in p.stderr, p.stderr.strip())
else:
    sys.exit(f"unknown case {case}")
sys.exit(1 if failures else 0)
