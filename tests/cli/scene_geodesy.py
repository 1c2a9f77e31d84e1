#!/usr/bin/env python3
"""`caligo scene info` against PROJ (Debian's python3-pyproj): each runway end's latitude,
longitude and height, from its east/north/up in the scene frame, through PROJ's own
geodetic -> geocentric -> topocentric pipeline at the scene's origin.
    scene_geodesy.py CALIGO [SCENE]
Exit 77 (skipped) when pyproj is missing, except under CI=true, where that is a failure."""
import json
import os
import subprocess
import sys

try:
    from pyproj import Transformer
except ImportError:
    print("pyproj is not installed (scripts/debian-packages.txt lists python3-pyproj)")
    sys.exit(1 if os.environ.get("CI") == "true" else 77)

caligo = sys.argv[1]
scene = sys.argv[2] if len(sys.argv) > 2 else "default"
info = json.loads(subprocess.run([caligo, "scene", "info", "--scene", scene, "--json"],
                                 check=True, capture_output=True, text=True).stdout)
o = info["origin"]
enu = Transformer.from_pipeline(
    "+proj=pipeline +step +proj=cart +ellps=WGS84 "
    f"+step +proj=topocentric +ellps=WGS84 +lat_0={o['lat']} +lon_0={o['lon']} +h_0={o['elevation_m']}")
failures = 0
ends = [e for r in info["runways"] for e in r["ends"]]
if not ends:
    print("the scene has no runway ends"); sys.exit(1)
for e in ends:
    # The scene's runway surfaces lie in its tangent plane: up = 0 at the origin's elevation.
    lon, lat, h = enu.transform(e["east_m"], e["north_m"], 0.0, direction="INVERSE")
    d_lat, d_lon, d_h = abs(lat - e["lat"]), abs(lon - e["lon"]), abs(h - e["elevation_m"])
    ok = d_lat < 1e-9 and d_lon < 1e-9 and d_h < 1e-3
    print(f"{e['designator']:>4}: caligo {e['lat']:.9f} {e['lon']:.9f} {e['elevation_m']:.3f} m"
          f"  PROJ {lat:.9f} {lon:.9f} {h:.3f} m  {'ok' if ok else 'DIFFERENT'}")
    failures += not ok
sys.exit(1 if failures else 0)
