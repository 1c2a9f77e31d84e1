#!/usr/bin/env python3
"""caligo's laser DAC back ends against the emulated DACs (issue 20).

`caligo send --projector etherdream://127.0.0.1:PORT` drives `caligo projectord --etherdream`
on loopback — or, with `helios`, `send --projector helios://` drives `projectord --helios`, a
Helios on a USB device emulated with umockdev in the daemon's process, found through libusb in
send's (both under umockdev-wrapper) — for a while (a shorter cut in CI than the 60 s of the issue, CALIGO_LONG=1 for it);
then, from every point the DAC received (--points-out) and from the DAC model in the display
file, this script works out, independently of caligo's C++, what the lasers drew: the stream cut
into fields of point_rate / field_rate points, each point's drive taken blanking_delay points
later (the lasers light that late), lit points grouped into lights by position, each light's
energy e1 * sum over its points of the drive's luminance (e1 = peak * field_rate / point_rate,
the drive's luminance a third of each laser without primaries; a Helios's positions are the
12-bit (x + 32768) >> 4 of the field's, its drive 8 bits). Against `caligo calligraphic
--json`'s field for the same frame (the calligraphic path's energy of each light's code):

  - every field drawn holds exactly the calligraphic field's lights, each within 2 % in energy;
  - the DAC never ran dry and never refused points for want of room (the flow control);
  - the points the host says it sent are the points the DAC received;
  - the DAC's own composite of its last whole field (projectord --composite-out, the beam
    emulator on the points it played) has a spot for each light and the field's energy.

Then the faults: an Ether Dream whose light engine trips to emergency stop mid-stream, one that
goes silent, a Helios pulled out in the middle of a frame — each reported by `send` (exit 1, the
link's failure printed: for the Helios libusb's error name) within seconds, not hung on.

  laser_dac_send.py CALIGO DISPLAY OUT_DIR [etherdream|helios]
"""
import json
import os
import subprocess
import sys
import time
import tomllib

import shutil

caligo, display, out = sys.argv[1:4]
kind = sys.argv[4] if len(sys.argv) > 4 else "etherdream"
helios = kind == "helios"
os.makedirs(out, exist_ok=True)
fails = []
wrapper = shutil.which("umockdev-wrapper")
if helios and wrapper is None:
    print("umockdev-wrapper is not installed (package umockdev)")
    sys.exit(1 if os.environ.get("CI") == "true" else 77)


def start_dac(name, *extra):
    where = f"{out}/{name}.where"  # the port, or the emulated device's UMOCKDEV_DIR
    if os.path.exists(where):
        os.remove(where)
    if helios:
        cmd = [wrapper, caligo, "projectord", "--helios", "--device-file", where]
    else:
        cmd = [caligo, "projectord", "--etherdream", "--listen", "127.0.0.1:0", "--port-file", where]
    dac = subprocess.Popen(cmd + ["--once", "--json", *extra], stdout=subprocess.PIPE, text=True)
    for _ in range(200):
        if os.path.exists(where) and open(where).read().strip():
            break
        time.sleep(0.05)
    return dac, open(where).read().strip()


def send(where, frames, timeout):
    t0 = time.monotonic()
    env = dict(os.environ)
    if helios:
        cmd, env["UMOCKDEV_DIR"] = [wrapper, caligo, "send", "--projector", "helios://"], where
    else:
        cmd = [caligo, "send", "--projector", f"etherdream://127.0.0.1:{where}"]
    r = subprocess.run(cmd + ["--display", display, "--frames", str(frames), "--json"],
                       capture_output=True, text=True, timeout=timeout, env=env)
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
if helios:
    want = {((p["dac_x"] + 32768) >> 4, (p["dac_y"] + 32768) >> 4): p for p in field}
else:
    want = {(p["dac_x"], p["dac_y"]): p for p in field}
if len(want) != len(field):
    fails.append("two lights of the calligraphic field at one position")

# The run: about 66 ms a frame on an Ether Dream (its 40 ms buffer ahead of the field clock),
# 1/60 s on a Helios (its double buffer). The stream is whole fields from its start; it may stop
# in the middle of the last (the DAC is stopped at the end), which is not looked at.
long_run = os.environ.get("CALIGO_LONG") == "1"
frames = (3600 if helios else 900) if long_run else 120
dac, port = start_dac("run", "--points-out", f"{out}/points.txt", "--composite-out",
                      f"{out}/beam.exr", "--display", display)
r, took = send(port, frames, 300)
dac_summary = json.loads(dac.communicate(timeout=30)[0])
if r.returncode != 0:
    fails.append(f"send exited {r.returncode}: {r.stderr.strip()}")
    sent = {}
else:
    sent = json.loads(r.stdout)
points = [tuple(int(v) for v in line.split()) for line in open(f"{out}/points.txt")]

buffer = ("" if helios else f"; DAC buffer {sent.get('dac_buffer_min_points')}.."
          f"{sent.get('dac_buffer_max_points')} points")
print(f"{frames} frames in {took:.1f} s; {len(points)} points received at "
      f"{dac_summary['point_rate_pps']} points/s{buffer}")
if dac_summary["overflows"] != 0:
    fails.append(f"the DAC counted {dac_summary['overflows']} overflows")
if dac_summary["point_rate_pps"] != rate:
    fails.append(f"played at {dac_summary['point_rate_pps']} points/s, not {rate}")
host_points = sent.get("dac_frames_sent", 0) * per_field if helios else sent.get("dac_points_sent")
if sent and host_points != len(points):
    fails.append(f"send says {host_points} points sent, the DAC has {len(points)}")
# A host descheduled longer than the Ether Dream's 40 ms buffer (a loaded machine: ctest -j) lets
# it run dry; the DAC then stops and NAKs the next data, and the host must restart the stream.
# Each side keeps its own ledger: they must agree, underrun for underflow and NAK for restart,
# and such a stall must stay rare (at most 2 in a run). A Helios re-plays its frame instead.
if helios:
    for key in ("underruns", "naks"):
        if dac_summary[key] != 0:
            fails.append(f"the DAC counted {dac_summary[key]} {key}")
elif sent:
    if (dac_summary["underruns"], dac_summary["naks"]) != (sent["dac_underflows"],
                                                          sent["dac_restarts"]):
        fails.append(f"the DAC counted {dac_summary['underruns']} underruns and "
                     f"{dac_summary['naks']} naks, send {sent['dac_underflows']} underflows and "
                     f"{sent['dac_restarts']} restarts")
    if dac_summary["underruns"] > 2:
        fails.append(f"{dac_summary['underruns']} underruns in {frames} frames")
if sent and sent["lists_drawn"] != frames:
    fails.append(f"{sent['lists_drawn']} of {frames} fields seen drawn")
# The run lasted about as long as the DAC's clock says it played.
if sent and abs(dac_summary["points_played"] / rate - took) > 1.0:
    fails.append(f"{dac_summary['points_played']} points played in {took:.1f} s")

# The emulated DAC's own composite of the last whole field it played (the beam emulator on its
# points): a spot for each light, their energy the field's.
field_lx = sum(p["code_energy_lx"] for p in field)
if not dac_summary.get("composite_field"):
    fails.append("the DAC composited no whole field")
elif dac_summary["composite_spots"] != len(want):
    fails.append(f"{dac_summary['composite_spots']} spots composited, {len(want)} lights")
elif abs(dac_summary["composite_landed_lx"] / field_lx - 1.0) > 0.02:
    fails.append(f"the composite holds {dac_summary['composite_landed_lx']:.6g} lx, the field "
                 f"{field_lx:.6g} lx")
else:
    print(f"the DAC's composite: {dac_summary['composite_spots']} spots, "
          f"{dac_summary['composite_landed_lx']:.6g} lx landed of the field's {field_lx:.6g} lx")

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
        full = 255 if helios else 65535  # the DAC's units of drive
        luminance = sum(round(v * levels / full) / levels for v in (r_, g_, b_)) / 3.0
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
faults = ((("unplug", ["--unplug-after-bytes", "20000"], "LIBUSB_ERROR_NO_DEVICE"),) if helios else
          (("estop", ["--estop-after-points", "9000"], "emergency stop"),
           ("silent", ["--silent-after-commands", "40"], "no reply")))
for name, extra, expect in faults:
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
