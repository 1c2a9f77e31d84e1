#!/usr/bin/env python3
"""caligo's Ether Dream back end against the emulated DAC (issue 20).

`caligo send --projector etherdream://127.0.0.1:PORT` drives `caligo projectord --etherdream`
on loopback for a while (a shorter cut in CI than the 60 s of the issue, CALIGO_LONG=1 for it);
then, from every point the DAC received (--points-out) and from the DAC model in the display
file, this script works out, independently of caligo's C++, what the lasers drew: the stream cut
into fields of point_rate / field_rate points, each point's drive taken blanking_delay points
later (the lasers light that late), lit points grouped into lights by position, each light's
energy e1 * sum over its points of the drive's luminance (e1 = peak * field_rate / point_rate,
the drive's luminance a third of each laser without primaries). Against `caligo calligraphic
--json`'s field for the same frame (the calligraphic path's energy of each light's code):

  - every field drawn holds exactly the calligraphic field's lights, each within 2 % in energy;
  - the DAC never ran dry and never refused points for want of room (the flow control);
  - the points the host says it sent are the points the DAC received.

Then the faults: a DAC whose light engine trips to emergency stop mid-stream, and a DAC that
goes silent, are each reported by `send` (exit 0 from the loop, the link's failure printed) within
seconds, not hung on.

  ether_dream_send.py CALIGO DISPLAY OUT_DIR
"""
import json
import os
import subprocess
import sys
import time
import tomllib

caligo, display, out = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
fails = []


def start_dac(name, *extra):
    port_file = f"{out}/{name}.port"
    if os.path.exists(port_file):
        os.remove(port_file)
    dac = subprocess.Popen(
        [caligo, "projectord", "--etherdream", "--listen", "127.0.0.1:0", "--port-file",
         port_file, "--once", "--json", *extra],
        stdout=subprocess.PIPE, text=True)
    for _ in range(200):
        if os.path.exists(port_file) and open(port_file).read().strip():
            break
        time.sleep(0.05)
    return dac, int(open(port_file).read())


def send(port, frames, timeout):
    t0 = time.monotonic()
    r = subprocess.run(
        [caligo, "send", "--display", display, "--projector", f"etherdream://127.0.0.1:{port}",
         "--frames", str(frames), "--json"],
        capture_output=True, text=True, timeout=timeout)
    return r, time.monotonic() - t0


model = tomllib.load(open(display, "rb"))["dac"]
rate, field_rate = model["point_rate_pps"], model["field_rate_hz"]
per_field = round(rate / field_rate)
delay = round(model["blanking_delay_s"] * rate)
e1 = model["peak_illuminance_lx"] * field_rate / rate
levels = (1 << model["intensity_bits"]) - 1

# The calligraphic path's field of the centre channel (send's default channel).
cal = json.loads(subprocess.run([caligo, "calligraphic", "--display", display, "--json"],
                                capture_output=True, text=True, check=True).stdout)
field = cal["channels"][len(cal["channels"]) // 2]["field"]
want = {(p["dac_x"], p["dac_y"]): p for p in field}
if len(want) != len(field):
    fails.append("two lights of the calligraphic field at one position")

# The run: about 37 ms a frame (the DAC's buffer ahead of the field clock).
long_run = os.environ.get("CALIGO_LONG") == "1"
frames = 1600 if long_run else 120
dac, port = start_dac("run", "--points-out", f"{out}/points.txt")
r, took = send(port, frames, 300)
dac_summary = json.loads(dac.communicate(timeout=30)[0])
if r.returncode != 0:
    fails.append(f"send exited {r.returncode}: {r.stderr.strip()}")
    sent = {}
else:
    sent = json.loads(r.stdout)
points = [tuple(int(v) for v in line.split()) for line in open(f"{out}/points.txt")]

print(f"{frames} frames in {took:.1f} s; {len(points)} points received at "
      f"{dac_summary['point_rate_pps']} points/s; DAC buffer "
      f"{sent.get('dac_buffer_min_points')}..{sent.get('dac_buffer_max_points')} points")
for key in ("underruns", "overflows", "naks"):
    if dac_summary[key] != 0:
        fails.append(f"the DAC counted {dac_summary[key]} {key}")
if dac_summary["point_rate_pps"] != rate:
    fails.append(f"played at {dac_summary['point_rate_pps']} points/s, not {rate}")
if sent and sent["dac_points_sent"] != len(points):
    fails.append(f"send says {sent['dac_points_sent']} points sent, the DAC has {len(points)}")
if sent and (sent["dac_underflows"] != 0 or sent["dac_restarts"] != 0):
    fails.append(f"underflows {sent['dac_underflows']}, restarts {sent['dac_restarts']}")
if sent and sent["frames_executed"] != frames:
    fails.append(f"{sent['frames_executed']} of {frames} fields seen drawn")
if len(points) % per_field != 0:
    fails.append(f"{len(points)} points is not whole fields of {per_field}")
# The run lasted about as long as the DAC's clock says it played.
if sent and abs(sent["dac_points_played"] / rate - took) > 1.0:
    fails.append(f"{sent['dac_points_played']} points played in {took:.1f} s")

worst = 0.0
fields = len(points) // per_field
for f in range(fields):
    pts = points[f * per_field:(f + 1) * per_field]
    lights = {}
    for k in range(per_field):
        x, y = pts[k][0], pts[k][1]
        r_, g_, b_ = pts[(k - delay) % per_field][2:5]  # lit blanking_delay points after driven
        if r_ == 0 and g_ == 0 and b_ == 0:
            continue
        luminance = sum(round(v * levels / 65535) / levels for v in (r_, g_, b_)) / 3.0
        lights[(x, y)] = lights.get((x, y), 0.0) + e1 * luminance
    if set(lights) != set(want):
        fails.append(f"field {f}: lights at {len(lights)} positions, the calligraphic field has "
                     f"{len(want)} ({len(set(lights) - set(want))} not in it)")
        break
    for pos, e in lights.items():
        err = e / want[pos]["code_energy_lx"] - 1.0
        worst = max(worst, abs(err))
        if abs(err) > 0.02:
            fails.append(f"field {f}: light {want[pos]['light_id']} drew {e:.6g} lx, its code "
                         f"{want[pos]['code_energy_lx']:.6g} lx ({err:+.2%})")
print(f"{fields} fields of {per_field} points, each the calligraphic field's {len(want)} lights; "
      f"worst energy error {worst:.3%} (limit 2 %)")

# Faults: the DAC's light engine trips mid-stream; the DAC goes silent.
for name, extra, expect in (("estop", ["--estop-after-points", "9000"], "emergency stop"),
                            ("silent", ["--silent-after-commands", "40"], "no reply")):
    dac, port = start_dac(name, *extra)
    r, took = send(port, 600, 60)
    dac.communicate(timeout=30)
    said = r.stdout + r.stderr
    if expect not in said:
        fails.append(f"{name}: send did not report '{expect}' (exit {r.returncode}): {said[-300:]}")
    if took > 20:
        fails.append(f"{name}: send took {took:.1f} s to give up")
    print(f"{name}: reported in {took:.1f} s, exit {r.returncode}")

if fails:
    print("FAIL\n  " + "\n  ".join(fails))
    sys.exit(1)
print("PASS")
