#!/usr/bin/env python3
"""`caligo qtg` as a user runs it, against hand calculations and the Part 60 tolerances.
    qtg_session.py CALIGO vgs|layered|features|report|errors"""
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
    p = subprocess.run([caligo, *args], capture_output=True, text=True)
    if p.returncode != code:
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
