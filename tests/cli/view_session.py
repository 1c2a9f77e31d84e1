#!/usr/bin/env python3
"""`caligo view` driven by a script in a hidden window (run by CTest under xvfb-run, Mesa's
llvmpipe). Cases:
  session  the RVR from 1800 ft to 700 ft: the overlay's farthest seen edge light within one
           edge-light spacing (60 m) of 549 m, then of 213 m; a pick at the screen position
           `caligo schedule` gives an edge light returns that light's id, kind and real-world V,
           with its measured V_d; the screenshots are PNGs of the window's size, not blank
  timeline a condition timeline played, paused, sought: the RVR set follows it (interpolated
           between its keyframes); `mode raster` puts every light on the video; one channel
           shown alone
  refine   the threshold tool and the light tool (the paper's Figs. 9 and 8): a control point
           moved, the edge lights' candela raised, a non-monotone edit refused, both files saved;
           `caligo check` with those files measures the same V_d light by light (0.1 %); a
           malformed file is refused in the window (the curve kept) and at the command line
           (exit 2) with the same message; save -> load -> save gives the same bytes but the time
  errors   a bad script line, a channel there is not: exit 2 naming file:line
    view_session.py CALIGO OUT_DIR CASE"""
import json
import os
import struct
import subprocess
import sys
import zlib

caligo, out, case = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(out, exist_ok=True)
failures = 0


def check(ok, what):
    global failures
    print(("ok    " if ok else "FAIL  ") + what)
    failures += not ok


def png_rgb(path):
    """Width, height and the distinct grey-or-colour values of an 8-bit RGB PNG (filters 0-4)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, idat, w = 8, b"", 0
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour == 2, "not 8-bit RGB"
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), 3 * w, [], bytearray(3 * w)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b, c = prev[i], prev[i - 3] if i >= 3 else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, rows


def view(script_text, name, *extra):
    path = os.path.join(out, name)
    with open(path, "w") as f:
        f.write(script_text)
    return subprocess.run([caligo, "view", "--offscreen", "--script", path, *extra],
                          capture_output=True, text=True, timeout=600)


if case == "session":
    # The light to pick: the farthest edge light the scheduler sees in the centre channel at
    # 700 ft, on the default display (1920 x 1080), from the same eye.
    lights_file = os.path.join(out, "lights.json")
    subprocess.run([caligo, "schedule", "--rvr", "700ft", "--dump-lights", lights_file],
                   check=True, capture_output=True)
    lights = json.load(open(lights_file))
    edge = [l for l in lights if l["kind"] == "edge" and l["channel"] == 1 and
            l["visibility_ratio"] >= 2.0]
    target = max(edge, key=lambda l: l["range_m"])
    shot1, shot2 = os.path.join(out, "rvr1800.png"), os.path.join(out, "rvr700-vd.png")
    r = view(f"""# RVR 1800 ft, then 700 ft; a pick; screenshots
0 rvr 1800ft
0 screenshot {shot1}
1 rvr 700ft
1.5 pick {target['screen_x']:.3f} {target['screen_y']:.3f} 1
2 view visibility
2 screenshot {shot2}
""", "session.script", "--window", "1600x900")
    print(r.stderr.strip())
    check(r.returncode == 0, f"exit 0 (got {r.returncode})")
    events = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    check(len(events) == 6, f"one line a script action ({len(events)})")
    if len(events) == 6:
        spacing = 60.0
        for e, rvr_m in ((events[0], 1800 * 0.3048), (events[2], 700 * 0.3048)):
            o = e["overlay"]
            seen = o["farthest_seen_m"].get("edge", 0.0)
            check(abs(o["rvr_set_m"] - rvr_m) < 0.01, f"RVR set {o['rvr_set_m']:.1f} m")
            check(abs(seen - rvr_m) <= spacing,
                  f"farthest seen edge light {seen:.1f} m within {spacing:.0f} m of {rvr_m:.1f} m")
        p = events[3].get("pick", {})
        check(p.get("found") is True, "the pick found a light")
        check(p.get("id") == target["id"], f"the pick's id {p.get('id')} is the light under the "
              f"cursor {target['id']}")
        check(p.get("kind") == "edge", f"kind {p.get('kind')}")
        check(abs(p.get("visibility", 0) - target["visibility_ratio"]) <=
              1e-6 * target["visibility_ratio"], f"V {p.get('visibility')} is the scheduler's "
              f"{target['visibility_ratio']}")
        check(p.get("display_visibility", 0) >= 1.0 and p.get("seen") is True,
              f"measured V_d {p.get('display_visibility')} (seen)")
        check(abs(p.get("distance_m", 0) - target["range_m"]) < 0.01, "its distance")
        for e, shot in ((events[1], shot1), (events[5], shot2)):
            check(e.get("screenshot") == shot, f"screenshot event names {shot}")
            w, h, rows = png_rgb(shot)
            check((w, h) == (1600, 900), f"{os.path.basename(shot)} is {w} x {h}")
            # The display, right of the panel (which takes the top left): lights over the fog.
            right = [row[3 * 600:] for row in rows]
            values = set()
            for row in right:
                values.update(row[::3])
            lit = sum(1 for row in right for v in row[::3] if v > 100)
            check(len(values) > 8 and lit > 20,
                  f"{os.path.basename(shot)} shows lights ({len(values)} levels, {lit} bright "
                  "pixels right of the panel)")
elif case == "timeline":
    timeline = os.path.join(out, "timeline.toml")
    with open(timeline, "w") as f:
        f.write('[[keyframe]]\nt = "0s"\nrvr = "1800ft"\n\n[[keyframe]]\nt = "10s"\nrvr = "700ft"\n')
    shot = os.path.join(out, "centre-raster.png")
    r = view(f"""0 play
5 pause
6 seek 10
6 mode raster
7 channel 1
7 screenshot {shot}
""", "timeline.script", "--timeline", timeline, "--window", "800x450")
    print(r.stderr.strip())
    check(r.returncode == 0, f"exit 0 (got {r.returncode})")
    events = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    check(len(events) == 6, f"one line a script action ({len(events)})")
    if len(events) == 6:
        half = (1800 + 700) / 2 * 0.3048
        o = events[1]["overlay"]
        check(abs(events[1]["t_s"] - 5.0) < 1e-9, f"paused at t = {events[1]['t_s']} s")
        check(abs(o["rvr_set_m"] - half) < 0.01,
              f"RVR set at 5 s {o['rvr_set_m']:.2f} m: halfway, {half:.2f} m")
        o = events[2]["overlay"]
        check(abs(o["rvr_set_m"] - 700 * 0.3048) < 0.01, f"after seek 10: {o['rvr_set_m']:.2f} m")
        o0, o = events[2]["overlay"], events[3]["overlay"]
        check(o0["calligraphic_lights"] > 0 and o0["mode"] == "mixed",
              f"mixed: {o0['calligraphic_lights']} lights on the beam")
        check(o["mode"] == "raster" and o["calligraphic_lights"] == 0 and o["raster_lights"] > 0,
              f"raster: {o['raster_lights']} raster lights, {o['calligraphic_lights']} on the beam")
        check(abs(o["farthest_seen_m"].get("edge", 0) - 700 * 0.3048) <= 60.0,
              f"raster: farthest seen edge light {o['farthest_seen_m'].get('edge', 0):.1f} m")
        w, h, rows = png_rgb(shot)
        check((w, h) == (800, 450), f"{w} x {h}")
elif case == "refine":
    t1, l1 = os.path.join(out, "threshold.toml"), os.path.join(out, "lights.toml")
    t2, l2 = os.path.join(out, "threshold-again.toml"), os.path.join(out, "lights-again.toml")
    d1, d2 = os.path.join(out, "viewer-lights.json"), os.path.join(out, "viewer-lights-2.json")
    bad = os.path.join(out, "bad-threshold.toml")
    with open(bad, "w") as f:
        f.write('format = "caligo.threshold-calibration"\nversion = 1\n\n[[point]]\n'
                'log10_background_cd_m2 = 0.0\nlog10_treshold_lx = -5.0\n')
    # Point 3 (log10 B = -2) raised: the curve changes over the night's backgrounds (the scene's
    # 1e-3 cd/m2, the display's 0.02 cd/m2 black), so both the instrument and V_d follow it.
    r = view(f"""0 threshold-point 3 -2 -5.8
0 light edge candela 20000
1 threshold-point 4 0.5 -5.5
1 save-threshold {t1}
1 save-lights {l1}
1 dump-lights {d1}
2 load-threshold {bad}
2 dump-lights {d2}
3 load-threshold {t1}
3 load-lights {l1}
3 save-threshold {t2}
3 save-lights {l2}
""", "refine.script", "--window", "800x450", "--author", "test")
    print(r.stderr.strip())
    check(r.returncode == 0, f"exit 0 (got {r.returncode})")
    events = [json.loads(l) for l in r.stdout.splitlines() if l.startswith("{")]
    check(len(events) == 12, f"one line a script action ({len(events)})")
    if len(events) == 12:
        rvr = 1200 * 0.3048
        check(all(abs(e["overlay"]["rvr_set_m"] - rvr) < 0.01 for e in events),
              "the RVR set stays through every edit (the instrument follows the curve)")
        check("error" not in events[0] and "error" not in events[1], "the edits applied")
        e = events[2].get("error", "")
        check(e.startswith("refused:") and "control point 5 does not increase" in e,
              f"a non-monotone edit refused: {e}")
        e = events[6].get("error", "")
        check(bad + ":6:" in e and "log10_treshold_lx" in e, f"a malformed file refused: {e}")
        same = json.load(open(d1))["mixed"] == json.load(open(d2))["mixed"]
        check(same, "the curve kept after the malformed file (the same V_d, light by light)")
        r2 = subprocess.run([caligo, "check", "--threshold", "custom", "--calibration", bad],
                            capture_output=True, text=True)
        check(r2.returncode == 2 and e in r2.stderr,
              f"the same file at the command line: exit {r2.returncode}, {r2.stderr.strip()}")
        for a, b in ((t1, t2), (l1, l2)):
            x = [l for l in open(a) if not l.startswith("time = ")]
            y = [l for l in open(b) if not l.startswith("time = ")]
            check(x == y, f"save -> load -> save: {os.path.basename(b)} is "
                  f"{os.path.basename(a)} but the time")
        text = open(t1).read()
        check('author = "test"' in text and "point 3: (-2, " in text and "[history]" in text,
              "the curve's history: author and the edit")
        check("edge: intensity_cd 10000 -> 20000" in open(l1).read(), "the lights' history")
    checked = os.path.join(out, "check-lights.json")
    r = subprocess.run([caligo, "check", "--threshold", "custom", "--calibration", t1,
                        "--light-overrides", l1, "--dump-lights", checked, "--json"],
                       capture_output=True, text=True, timeout=600)
    check(r.returncode in (0, 1), f"caligo check ran (exit {r.returncode}) {r.stderr.strip()}")
    if os.path.exists(checked) and os.path.exists(d1):
        viewer_lights = {l["id"]: l for l in json.load(open(d1))["mixed"]}
        check_lights = {l["id"]: l for l in json.load(open(checked))["mixed"]}
        check(set(viewer_lights) == set(check_lights),
              f"the same lights ({len(viewer_lights)} and {len(check_lights)})")
        worst, seen = 0.0, 0
        for i, v in viewer_lights.items():
            c = check_lights.get(i)
            if c is None or not v["seen"]:
                continue
            seen += 1
            worst = max(worst, abs(v["display_visibility"] - c["display_visibility"]) /
                        v["display_visibility"])
        check(seen > 10 and worst <= 1e-3,
              f"check's V_d is the viewer's: {seen} lights seen, worst {100 * worst:.4f} %")
        # The files made a difference: without them (ICAO, the scene's candela) V_d is another.
        plain = os.path.join(out, "check-plain.json")
        p = subprocess.run([caligo, "check", "--dump-lights", plain, "--json"], capture_output=True,
                           text=True, timeout=600)
        sigma_refined = json.loads(r.stdout)["conditions"]["sigma_per_m"]
        sigma_plain = json.loads(p.stdout)["conditions"]["sigma_per_m"]
        check(abs(sigma_refined - sigma_plain) > 1e-3 * sigma_plain,
              f"the instrument followed the refinement: sigma {sigma_plain:.6f} -> "
              f"{sigma_refined:.6f} /m for the same RVR")
        plain_lights = {l["id"]: l for l in json.load(open(plain))["mixed"]}
        changed = [i for i, l in check_lights.items() if l["kind"] == "edge" and l["seen"] and
                   i in plain_lights and abs(l["display_visibility"] -
                   plain_lights[i]["display_visibility"]) > 0.05 * l["display_visibility"]]
        check(len(changed) >= 5, f"{len(changed)} edge lights' V_d moved by more than 5 % from "
              "the unrefined display's")
elif case == "errors":
    r = view("0 rvr 700ft\n1 zoom 2\n", "bad.script")
    check(r.returncode == 2, f"a bad line: exit 2 (got {r.returncode})")
    check("bad.script:2: unknown action 'zoom'" in r.stderr, r.stderr.strip())
    r = view("0 channel 7\n", "channel.script", "--channels", "3")
    check(r.returncode == 2, f"no channel 7: exit 2 (got {r.returncode})")
    check("channel.script:1: there is no channel 7" in r.stderr, r.stderr.strip())
    r = view("0 step edge=9\n", "step.script")
    check(r.returncode == 2 and "step.script:1: step:" in r.stderr,
          f"a step that is not 1..5: exit 2 naming the line ({r.returncode}: {r.stderr.strip()})")
    # Without a script: one frame, the screenshot, exit 0.
    shot = os.path.join(out, "one-frame.png")
    r = subprocess.run([caligo, "view", "--offscreen", "--screenshot", shot, "--window", "640x360",
                        "--channels", "1"], capture_output=True, text=True, timeout=600)
    check(r.returncode == 0, f"--offscreen --screenshot: exit 0 ({r.returncode}: {r.stderr.strip()})")
    if r.returncode == 0:
        w, h, rows = png_rgb(shot)
        check((w, h) == (640, 360), f"one frame written, {w} x {h}")
else:
    print("unknown case " + case)
    sys.exit(2)
sys.exit(1 if failures else 0)
