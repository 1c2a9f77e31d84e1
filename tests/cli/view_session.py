#!/usr/bin/env python3
"""`caligo view` driven by a script in a hidden window (run by CTest under xvfb-run, Mesa's
llvmpipe). Cases:
  session  the RVR from 1800 ft to 700 ft: the overlay's farthest seen edge light within one
           edge-light spacing (60 m) of 549 m, then of 213 m; a pick at the screen position
           `caligo schedule` gives an edge light returns that light's id, kind and real-world V,
           with its measured V_d; the screenshots are PNGs of the window's size, not blank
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
else:
    print("unknown case " + case)
    sys.exit(2)
sys.exit(1 if failures else 0)
