#!/usr/bin/env python3
"""caligo as a CIGI image generator, end to end on loopback.
    ig_session.py CALIGO WORKDIR {approach|malformed|channels}

approach:  `caligo cigi-host` flies 5 km to touchdown and the roll-out (1200 ft, night) against
           `caligo ig --sync host`: a Start of Frame for every host frame, the IG's eye on the
           entity the host placed, on the runway the farthest visible edge light within one
           light spacing (60 m) of the RVR; Wireshark's CIGI dissector (tshark) reads the IG's
           capture of the session: the host's visibility, date and hour, the ownship's position
           and the IG's Start of Frame, field by field.
malformed: truncated datagrams, a wrong size field, CIGI 2, a bad byte-swap magic and random
           bytes between good host frames are counted in cigi_bad and skipped; every good frame
           is answered.
free:      `caligo ig --sync free` draws on its own 60 Hz clock with the latest state while the host
           sends at 20 Hz: more IG frames than host frames, each with the host frame it drew.
behind:    a host at 500 Hz against `caligo ig --sync host` paced by its projector's 60 Hz fields:
           every host frame is answered, the frames that were already overtaken are not drawn,
           and the last host frame is.
modes:     Operate draws, Standby draws nothing and blanks the projector, Operate again draws:
           the IG mode obeyed, the projector's own log showing the blank and the unblank.
channels:  three `caligo ig --channel 1|2|3` processes fed by one host, each driving its own
           `caligo projectord`: every light the one-process three-channel IG draws is drawn by
           exactly one channel process, and each projector draws fields.
Under CI=true a missing tshark fails the approach test; otherwise it is skipped (exit 77)."""
import json
import os
import random
import shutil
import socket
import struct
import subprocess
import sys
import time

caligo, work, case = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def wait_file(path, proc, seconds=20):
    end = time.time() + seconds
    while time.time() < end:
        if os.path.exists(path) and open(path).read().strip():
            return open(path).read().strip()
        if proc.poll() is not None:
            raise SystemExit(f"{proc.args[0]} exited {proc.returncode} before writing {path}")
        time.sleep(0.02)
    raise SystemExit(f"timed out waiting for {path}")


def start_ig(name, *extra):
    port_file = os.path.join(work, name + ".port")
    args = [caligo, "ig", "--cigi-port", "0", "--port-file", port_file, "--host-port", "0",
            "--log", os.path.join(work, name + ".jsonl"), "--json", *extra]
    out = open(os.path.join(work, name + ".json"), "w")
    err = open(os.path.join(work, name + ".err"), "w")
    p = subprocess.Popen(args, stdout=out, stderr=err)
    return p, int(wait_file(port_file, p))


def finish(p, name, timeout=60):
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        raise SystemExit(f"{name} did not exit")
    text = open(os.path.join(work, name + ".json")).read()
    if p.returncode != 0:
        print(open(os.path.join(work, name + ".err")).read())
        raise SystemExit(f"{name} exited {p.returncode}")
    return json.loads(text)


def log(name):
    return [json.loads(l) for l in open(os.path.join(work, name + ".jsonl"))]


def cigi_host(*args):
    r = subprocess.run([caligo, "cigi-host", "--listen", "127.0.0.1:0", "--json", *args],
                       capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        raise SystemExit(f"cigi-host exited {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def approach():
    tshark = shutil.which("tshark")
    if tshark is None and os.environ.get("CI") != "true":
        print("SKIP: tshark is not installed (scripts/debian-packages.txt lists it)")
        sys.exit(77)
    check(tshark is not None, "tshark is installed")
    capture = os.path.join(work, "ig.pcap")
    ig, port = start_ig("ig", "--channels", "1", "--capture", capture)
    host_log = os.path.join(work, "host.jsonl")
    h = cigi_host("--to", f"127.0.0.1:{port}", "--approach-from", "5km", "--visibility",
                  "1200ft", "--time", "2026-12-13T22:00Z", "--pace", "sof", "--log", host_log)
    ig.send_signal(2)
    s = finish(ig, "ig")
    n = h["frames_sent"]
    check(n > 6000, f"the host flew {n} frames (5 km at 70 m/s, then the roll-out)")
    check(s["host_frames"] == n and s["sof_sent"] == n,
          f"the IG read {s['host_frames']} host frames and sent {s['sof_sent']} Start of Frame")
    check(h["frames_acknowledged"] == n, f"{h['frames_acknowledged']} host frames acknowledged "
          "by a Start of Frame naming them")
    check(s["cigi_bad"] == 0, "no datagram refused")
    sent = {d["host_frame"]: d for d in (json.loads(l) for l in open(host_log))}
    drawn = {d["host_frame"]: d for d in log("ig")}
    # A host frame is drawn unless the next had already come (frames_skipped): with the host
    # waiting for each Start of Frame that is rare.
    check(len(drawn) + s["frames_skipped"] == n and s["frames_skipped"] < n // 100,
          f"{len(drawn)} frames drawn, {s['frames_skipped']} answered but not drawn")
    worst_m = max(max(abs(drawn[k]["eye"][a] - sent[k]["eye"][a])
                      for a in ("east_m", "north_m", "up_m")) for k in drawn)
    worst_deg = max(abs(drawn[k]["eye"]["heading_deg"] - sent[k]["eye"]["heading_deg"])
                    for k in drawn)
    check(worst_m < 1e-6 and worst_deg < 1e-4,
          f"the IG's eye follows the entity: {worst_m:.1e} m, {worst_deg:.1e} deg at worst "
          "(yaw travels as a 32-bit float)")
    ground = [d for d in drawn.values() if d["eye"]["up_m"] < 5.01]
    check(len(ground) > 1000, f"{len(ground)} frames on the runway")
    rvr = ground[0]["rvr_m"]
    far = [d["farthest_visible_m"]["edge"] for d in ground]
    check(all(abs(f - rvr) <= 60.0 for f in far),
          f"on the runway the farthest visible edge light is {min(far):.0f}..{max(far):.0f} m "
          f"at RVR {rvr:.1f} m (one light spacing: 60 m)")
    # Wireshark reads the capture as we meant it.
    fields = ["udp.dstport", "cigi.ig_control.host_frame_number", "cigi.entity_control.lat_xoff",
              "cigi.entity_control.lon_yoff", "cigi.entity_control.alt_zoff",
              "cigi.atmosphere_control.visibility_range", "cigi.celestial_sphere_control.date",
              "cigi.celestial_sphere_control.hour", "cigi.celestial_sphere_control.minute",
              "cigi.sof.ig_frame_number", "cigi.sof.last_host_frame_number"]
    cmd = [tshark, "-r", capture, "-c", "4", "-d", f"udp.port=={port},cigi", "-T", "fields",
           "-E", "separator=|", "-E", "occurrence=f"]
    for f in fields:
        cmd += ["-e", f]
    r = subprocess.run(cmd, capture_output=True, text=True)
    rows = [dict(zip(fields, line.split("|"))) for line in r.stdout.splitlines()]
    check(len(rows) == 4, f"tshark read {len(rows)} of the first 4 datagrams")
    if len(rows) == 4:
        first = sent[1]["ownship"]
        host1, sof1 = rows[0], rows[1]
        check(host1["cigi.ig_control.host_frame_number"] == "1", "host frame 1 read by tshark")
        check(abs(float(host1["cigi.entity_control.lat_xoff"]) - first["lat"]) < 1e-9 and
              abs(float(host1["cigi.entity_control.lon_yoff"]) - first["lon"]) < 1e-9 and
              abs(float(host1["cigi.entity_control.alt_zoff"]) - first["alt_m"]) < 1e-6,
              f"the ownship at {host1['cigi.entity_control.lat_xoff']}, "
              f"{host1['cigi.entity_control.lon_yoff']}, {host1['cigi.entity_control.alt_zoff']} m")
        check(abs(float(host1["cigi.atmosphere_control.visibility_range"]) - 365.76) < 1e-3,
              f"visibility {host1['cigi.atmosphere_control.visibility_range']} m (1200 ft)")
        check(host1["cigi.celestial_sphere_control.date"] == "12132026" and
              host1["cigi.celestial_sphere_control.hour"] == "22" and
              host1["cigi.celestial_sphere_control.minute"] == "0",
              "Celestial Sphere: 12132026, 22:00")
        check(sof1["cigi.sof.ig_frame_number"] == "1" and
              sof1["cigi.sof.last_host_frame_number"] == "1",
              "our Start of Frame: IG frame 1 answering host frame 1")
        check(rows[3]["cigi.sof.last_host_frame_number"] == "2", "and 2 answering 2")


def malformed():
    ig, port = start_ig("ig", "--channels", "1", "--frames", "40")
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(2.0)

    def ig_control(frame, major=3, magic=0x8000, minor=3):
        return struct.pack(">BBBbBBHIII4x", 1, 24, major, 0, 1 | (minor << 4), 0, magic, frame, 0, 0)

    def entity(lat=47.44, lon=8.62, alt=700.0):
        return struct.pack(">BBHBBBxHHfffddd", 2, 48, 0, 1, 0, 255, 0, 0, 0.0, -3.0, 280.0,
                           lat, lon, alt)

    rng = random.Random(5)
    bad = [
        ig_control(100) + entity()[:30],                    # truncated
        ig_control(101) + b"\x02\x28" + entity()[2:],       # size field 40 for Entity Control
        ig_control(102, major=2) + entity(),                # CIGI 2
        ig_control(103, magic=0x1234) + entity(),           # neither byte order
        ig_control(104, minor=2) + entity(),                # CIGI 3.2
        bytes(rng.randrange(256) for _ in range(64)),       # random
        b"",                                                # empty
        ig_control(105) + bytes([0x0a, 0x00]) + bytes(30),  # a zero size
        bytes([24, 1]) + ig_control(106)[2:] + entity(),     # id and size bytes swapped
    ]
    def little(frame):  # the same host frame from a little-endian host
        return (struct.pack("<BBBbBBHIII4x", 1, 24, 3, 0, 1 | (3 << 4), 0, 0x8000, frame, 0, 0) +
                struct.pack("<BBHBBBxHHfffddd", 2, 48, 0, 1, 0, 255, 0, 0, 0.0, -3.0, 280.0,
                            47.44, 8.62, 700.0))

    answered, sent_bad, little_answered = 0, 0, 0
    for k in range(1, 41):
        # A bad datagram before the good frame (after it, it could reach the IG while the good
        # one is being answered, and have it skip drawing for a newer one).
        if k <= len(bad):
            rx.sendto(bad[k - 1], ("127.0.0.1", port))
            sent_bad += 1
        is_little = k % 4 == 0
        rx.sendto(little(k) if is_little else ig_control(k) + entity(), ("127.0.0.1", port))
        data, _ = rx.recvfrom(2048)
        fmt = "<I" if is_little else ">I"
        ok = data[0] == 101 and struct.unpack(fmt, data[16:20])[0] == k
        answered += ok
        little_answered += ok and is_little and data[6:8] == b"\x00\x80"
    s = finish(ig, "ig")
    check(answered == 40, f"{answered} of 40 good host frames answered with their Start of Frame")
    check(little_answered == 10, f"{little_answered} of 10 little-endian host frames answered in "
          "their byte order")
    check(s["host_frames"] == 40 and s["ig_frames"] == 40, f"{s['ig_frames']} frames drawn")
    check(s["frames_skipped"] == 0, "none skipped (each was answered before the next was sent)")
    check(s["cigi_bad"] == sent_bad, f"cigi_bad {s['cigi_bad']} of {sent_bad} bad datagrams: "
          f"{s['bad_reasons']}")
    lines = log("ig")
    check(lines[-1]["cigi_bad"] == sent_bad, "the log counts them too")


def free():
    ig, port = start_ig("ig", "--channels", "1", "--sync", "free", "--rate", "60Hz",
                        "--frames", "40")
    h = cigi_host("--to", f"127.0.0.1:{port}", "--approach-from", "2km", "--rate", "20Hz",
                  "--frames", "40")
    s = finish(ig, "ig")
    check(s["host_frames"] == 40, f"the IG read {s['host_frames']} of 40 host frames")
    check(s["ig_frames"] >= 60, f"{s['ig_frames']} IG frames drawn at 60 Hz for 40 host frames "
          "at 20 Hz (about 120)")
    check(s["sof_sent"] >= s["ig_frames"], f"{s['sof_sent']} Start of Frame, one per IG frame")
    check(h["sof_received"] >= s["ig_frames"], f"the host read {h['sof_received']} of them")
    lines = log("ig")
    seen = [d["host_frame"] for d in lines]
    check(seen == sorted(seen) and len(set(seen)) >= 30,
          f"each IG frame drew the latest host frame ({len(set(seen))} distinct, in order)")
    # The host's Rate Control moves the ownship on between its frames: every IG frame has an eye
    # of its own, further along the approach (east on runway 28's approach is decreasing).
    east = [d["eye"]["east_m"] for d in lines]
    distinct = len(set(round(x, 6) for x in east))
    check(distinct > 1.5 * len(set(seen)),
          f"{distinct} distinct eye positions in {len(lines)} IG frames for {len(set(seen))} host "
          "frames: the rates carry the eye between host frames")
    check(all(b <= a + 1e-6 for a, b in zip(east, east[1:])), "the eye only moves on")


def behind():
    pf = os.path.join(work, "projector.port")
    d = subprocess.Popen([caligo, "projectord", "--listen", "127.0.0.1:0", "--port-file", pf,
                          "--once"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ig, port = start_ig("ig", "--channels", "1", "--frames", "250", "--projector",
                        f"tcp://127.0.0.1:{wait_file(pf, d)}")
    h = cigi_host("--to", f"127.0.0.1:{port}", "--approach-from", "2km", "--rate", "500Hz",
                  "--frames", "250")
    s = finish(ig, "ig")
    d.wait(timeout=10)
    check(s["host_frames"] == 250 and s["sof_sent"] == 250 and h["frames_acknowledged"] == 250,
          f"all 250 host frames answered ({s['sof_sent']} Start of Frame, "
          f"{h['frames_acknowledged']} acknowledged)")
    check(s["frames_skipped"] > 0 and s["ig_frames"] + s["frames_skipped"] == 250,
          f"{s['ig_frames']} drawn, {s['frames_skipped']} overtaken and not drawn")
    check(s["ig_frames"] < 125, "fewer than half drawn: the IG keeps up by drawing the newest")
    check(log("ig")[-1]["host_frame"] == 250, "the last host frame is drawn")


def modes():
    pf = os.path.join(work, "projector.port")
    plog = os.path.join(work, "projector.log")
    d = subprocess.Popen([caligo, "projectord", "--listen", "127.0.0.1:0", "--port-file", pf,
                          "--once", "--log", plog], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    ig, port = start_ig("ig", "--channels", "1", "--frames", "90", "--projector",
                        f"tcp://127.0.0.1:{wait_file(pf, d)}")
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(2.0)
    modes_seen = []
    for k in range(1, 91):
        mode = 0 if 31 <= k <= 60 else 1  # Reset/Standby in the middle
        ig_control = struct.pack(">BBBbBBHIII4x", 1, 24, 3, 0, mode | (3 << 4), 0, 0x8000, k, 0, 0)
        # 600 m out on the 28 approach (scene info's threshold, 3 degrees)
        entity = struct.pack(">BBHBBBxHHfffddd", 2, 48, 0, 1, 0, 255, 0, 0, 0.0, -3.0, 280.0,
                             47.44658, 8.58746, 461.7)
        rx.sendto(ig_control + entity, ("127.0.0.1", port))
        data, _ = rx.recvfrom(2048)
        modes_seen.append(data[5] & 3)
        time.sleep(0.02)
    s = finish(ig, "ig")
    d.wait(timeout=10)
    check(s["host_frames"] == 90 and s["ig_frames"] == 60,
          f"{s['ig_frames']} of 90 host frames drawn: the 30 in Standby are not")
    check(modes_seen[:30] == [1] * 30 and modes_seen[30:60] == [0] * 30 and
          modes_seen[60:] == [1] * 30, "Start of Frame reports Operate, Standby, Operate")
    text = open(plog).read()
    check(text.count("frame param_set") == 2,
          f"the projector's log shows {text.count('frame param_set')} parameter frames: the "
          "blank at Standby and the unblank at Operate")
    check("watchdog blank" not in text, "no watchdog blank: the link kept its heartbeat")
    lines = log("ig")
    check([l["host_frame"] for l in lines] == list(range(1, 31)) + list(range(61, 91)),
          "frames 1..30 and 61..90 drawn")


def channels():
    daemons, ports = [], []
    for c in (1, 2, 3):
        pf = os.path.join(work, f"projector{c}.port")
        p = subprocess.Popen([caligo, "projectord", "--listen", "127.0.0.1:0", "--port-file", pf,
                              "--once"], stdout=subprocess.DEVNULL,
                             stderr=open(os.path.join(work, f"projector{c}.err"), "w"))
        daemons.append(p)
        ports.append(int(wait_file(pf, p)))
    igs, to = [], []
    for c in (1, 2, 3):
        p, port = start_ig(f"ig{c}", "--channels", "3", "--channel", str(c), "--log-light-ids",
                           "--projector", f"tcp://127.0.0.1:{ports[c - 1]}", "--frames", "120")
        igs.append(p)
        to += ["--to", f"127.0.0.1:{port}"]
    ref, ref_port = start_ig("all", "--channels", "3", "--log-light-ids", "--frames", "120")
    to += ["--to", f"127.0.0.1:{ref_port}"]
    # On the runway at the aiming point, 5 m up, the eye panning from 250 to 310 degrees: the
    # nearby edge lights cross the channels' borders.
    info = json.loads(subprocess.run([caligo, "scene", "info", "--json"], capture_output=True,
                                     text=True, check=True).stdout)
    end = info["runways"][0]["ends"][0]
    import math
    h_rad = math.radians(end["heading_deg"])
    e0 = end["east_m"] + 304.8 * math.sin(h_rad)
    n0 = end["north_m"] + 304.8 * math.cos(h_rad)
    csv = os.path.join(work, "pan.csv")
    with open(csv, "w") as f:
        f.write("t_s,east_m,north_m,up_m,heading_deg,pitch_deg,roll_deg\n")
        f.write(f"0,{e0},{n0},5,{end['heading_deg'] - 30},-2,0\n")
        f.write(f"2,{e0},{n0},5,{end['heading_deg'] + 30},-2,0\n")
    h = cigi_host(*to, "--trajectory", csv, "--frames", "120", "--visibility", "1800ft",
                  "--pace", "sof")
    check(h["frames_acknowledged"] == 120, f"{h['frames_acknowledged']} of 120 host frames "
          "answered")
    summaries = [finish(p, f"ig{c}") for c, p in zip((1, 2, 3), igs)]
    finish(ref, "all")
    for p in daemons:
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
    for c, s in zip((1, 2, 3), summaries):
        check(s["host_frames"] == 120, f"channel {c}: {s['host_frames']} host frames")
        check(s["lists_drawn"] > 0 and s["lists_lost"] == 0,
              f"channel {c}: its projector drew {s['lists_drawn']} fields, "
              f"{s['lists_lost']} lost")
    per = [{d["host_frame"]: d for d in log(f"ig{c}")} for c in (1, 2, 3)]
    every = {d["host_frame"]: d for d in log("all")}
    frames_checked, lights_checked, twice, missing = 0, 0, 0, 0
    for k, whole in every.items():
        if not all(k in p for p in per):
            continue
        want = set(whole["light_ids"]["raster"]) | set(whole["light_ids"]["calligraphic"])
        seen = {}
        for p in per:
            ids = p[k]["light_ids"]["raster"] + p[k]["light_ids"]["calligraphic"]
            for i in ids:
                seen[i] = seen.get(i, 0) + 1
        twice += sum(1 for v in seen.values() if v > 1)
        missing += len(want ^ set(seen))
        frames_checked += 1
        lights_checked += len(want)
    check(frames_checked >= 100, f"{frames_checked} host frames compared (drawn by all four)")
    for c, p in zip((1, 2, 3), per):
        n = sum(len(d["light_ids"]["raster"]) + len(d["light_ids"]["calligraphic"])
                for d in p.values())
        check(n > 0, f"channel {c} drew {n} lights over the 120 frames")
    check(lights_checked > 0, f"{lights_checked} light draws in the three-channel view")
    check(twice == 0 and missing == 0,
          f"every light drawn by exactly one channel ({twice} drawn twice, {missing} not the "
          "one-process view's)")


{"approach": approach, "malformed": malformed, "free": free, "behind": behind, "modes": modes,
 "channels": channels}[case]()
if failures:
    print(f"{len(failures)} checks failed")
    sys.exit(1)
