#!/usr/bin/python3
"""Writes the apt.dat fixtures of tests/data/apt/ from the format specification (X-Plane's
apt.dat 1000 and 1200 specifications: row codes, field order, lighting codes).

The airports are invented (their ICAO codes begin with X, which no real airport uses) but laid
out as real ones are: runway ends placed with PROJ's geodesic (pyproj.Geod, WGS-84) from a centre,
a true heading and a length, so the fixture's coordinates are what a survey would give. Run it
again only to change the fixtures; the tests read the files as they are committed.

    /usr/bin/python3 tests/data/apt/make_fixtures.py tests/data/apt
"""
import sys

from pyproj import Geod

GEOD = Geod(ellps="WGS84")


def offset(lat, lon, azimuth, distance):
    lon2, lat2, _ = GEOD.fwd(lon, lat, azimuth, distance)
    return lat2, lon2


def runway_ends(lat, lon, heading, length):
    """The two ends of a runway centred at lat, lon: the first end lies half a length back along
    the heading landed on it."""
    a = offset(lat, lon, heading + 180.0, length / 2.0)
    b = offset(lat, lon, heading, length / 2.0)
    return a, b


def ll(p):
    return f"{p[0]:.8f} {p[1]:.8f}"


def runway_row(width, surface, centreline, edge, ends, end_fields):
    """Row 100: width, surface, shoulder, smoothness, centreline lights, edge lights, distance
    signs, then per end: designator, lat, lon, displaced threshold, blast pad, markings, approach
    lighting, TDZ lights, REIL."""
    out = f"100 {width:.2f} {surface} 0 0.25 {centreline} {edge} 1"
    for (lat_lon, (designator, displaced, blast, markings, approach, tdz, reil)) in zip(ends, end_fields):
        out += f" {designator} {ll(lat_lon)} {displaced:.2f} {blast:.2f} {markings} {approach} {tdz} {reil}"
    return out


def along(p, heading, distance, left=0.0):
    """A point `distance` along `heading` from p, then `left` metres to its left."""
    q = offset(p[0], p[1], heading, distance)
    if left:
        q = offset(q[0], q[1], heading - 90.0, left)
    return q


def fixture_1000():
    rows = ["I", "1000 Version - data cycle 2026.12, caligo test fixture written from the apt.dat "
            "1000 specification.", ""]
    # XKLA: two runways, ALSF-II/MALSR and SSALR/SSALF, PAPIs, VASIs, a beacon, taxiway lights.
    rows.append("1   1420 0 0 XKLA Caligo Intl")
    rows.append("14 46.90500000 7.49000000 25 0 Tower")  # tower viewpoint (skipped)
    rows.append("19 46.89800000 7.50500000 1 WS")  # windsock (skipped)
    h1, l1 = 158.3, 3710.0
    a1 = runway_ends(46.90, 7.50, h1, l1)
    rows.append(runway_row(60, 2, 1, 3, a1, [("16", 0, 60, 3, 2, 1, 0), ("34", 0, 0, 3, 8, 0, 2)]))
    h2, l2 = 101.7, 2530.0
    a2 = runway_ends(46.905, 7.53, h2, l2)
    rows.append(runway_row(45, 1, 0, 2, a2, [("10", 0, 0, 2, 5, 0, 2), ("28", 300, 0, 2, 6, 0, 0)]))
    # Row 21: lat lon type orientation glide-path runway description.
    rows.append(f"21 {ll(along(a1[0], h1, 305, 60 / 2 + 15 + 13.5))} 2 {h1:.2f} 3.00 16 PAPI-4L")
    rows.append(f"21 {ll(along(a1[1], h1 + 180, 305, -(60 / 2 + 15 + 13.5)))} 3 {h1 + 180 - 360:.2f} 3.00 34 PAPI-4R")
    rows.append(f"21 {ll(along(a2[0], h2, 300, 45 / 2 + 20))} 1 {h2:.2f} 3.00 10 VASI")
    rows.append(f"21 {ll(along(a2[1], h2 + 180, 280, 45 / 2 + 20))} 5 {h2 + 180:.2f} 3.50 28 Tri-colour VASI")
    rows.append(f"21 {ll(along(a1[1], h1 + 180, 250, 40))} 4 {h1 + 180 - 360:.2f} 20.00 34 Shuttle PAPI")
    rows.append(f"21 {ll(along(a1[0], h1, 900, 120))} 6 250.00 0.00 16 Wig-wag")
    rows.append("18 46.90600000 7.49600000 1 BCN")
    # A lit taxiway: a centreline (both ways) along three straight nodes, its edge, a hold line.
    t0 = along(a1[0], h1, 400, -150)
    t1 = along(t0, h1, 640)
    t2 = along(t1, h1 + 90, 275)
    rows.append("120 Taxiway A centreline")
    rows.append(f"111 {ll(t0)} 1 101")
    rows.append(f"111 {ll(t1)} 1 101")
    rows.append(f"115 {ll(t2)}")
    e0 = along(t0, h1 + 90, 12)
    e1 = along(e0, h1, 640)
    rows.append("120 Taxiway A edge")
    rows.append(f"111 {ll(e0)} 102")
    rows.append(f"115 {ll(e1)}")
    hold0 = along(t0, h1 - 90, 20)
    hold1 = along(hold0, h1 + 90, 40)
    rows.append("120 Hold short A1")
    rows.append(f"111 {ll(hold0)} 4 103")
    rows.append(f"115 {ll(hold1)} 4")
    # A pavement with no lights, a boundary, startup locations and ATC (all read or skipped).
    rows.append("110 1 0.25 158.30 Apron")
    rows.append(f"111 {ll(along(t2, h1, 0, 50))}")
    rows.append(f"111 {ll(along(t2, h1, 200, 50))}")
    rows.append(f"113 {ll(along(t2, h1, 200, 150))}")
    rows.append("130 Boundary")
    rows.append(f"111 {ll(along(a1[0], h1, 0, 500))}")
    rows.append(f"113 {ll(along(a1[1], h1, 0, 500))}")
    rows.append("15 46.90400000 7.49500000 158.30 Gate 1")
    rows.append("50 12345 ATIS")
    rows.append("54 11890 Tower")
    rows.append("")
    # XSML: a small field, LIRL, ODALS and an omnidirectional REIL.
    rows.append("1    250 0 0 XSML Small Field")
    h3, l3 = 91.2, 1210.0
    a3 = runway_ends(47.10, 7.90, h3, l3)
    rows.append(runway_row(23, 3, 0, 1, a3, [("09", 0, 0, 1, 0, 0, 1), ("27", 0, 0, 1, 11, 0, 0)]))
    rows.append("18 47.10100000 7.90200000 1 BCN")
    rows.append("")
    # XHEL: a heliport, a helipad and its beacon.
    rows.append("17    900 0 0 XHEL City Heliport")
    rows.append("102 H1 47.00000000 7.70000000 0.00 20.00 20.00 1 0 0 0.25 0")
    rows.append("18 47.00010000 7.70010000 3 BCN")
    rows.append("")
    rows.append("99")
    return rows


def fixture_1200():
    rows = ["A", "1200 Generated by the caligo test fixture writer from the apt.dat 1200 "
            "specification.", ""]
    # XCVT: Calvert II/III and Calvert, MALSF/MALS with a displaced threshold, SALS/RAIL.
    rows.append("1     30 0 0 XCVT Calvert Field")
    rows.append("1302 city Nowhere")
    rows.append("1302 datum_lat 51.20000000")
    rows.append("1302 datum_lon -1.30000000")
    rows.append("1302 icao_code XCVT")
    h1, l1 = 52.4, 3020.0
    a1 = runway_ends(51.195, -1.305, h1, l1)
    rows.append(runway_row(45, 20, 1, 3, a1, [("05", 0, 0, 5, 4, 1, 0), ("23", 0, 0, 5, 3, 0, 0)]))
    h2, l2 = 127.9, 1810.0
    a2 = runway_ends(51.205, -1.29, h2, l2)
    rows.append(runway_row(30, 50, 0, 2, a2, [("13", 150, 50, 3, 9, 0, 0), ("31", 0, 0, 3, 10, 0, 0)]))
    h3, l3 = 21.6, 1530.0
    a3 = runway_ends(51.19, -1.285, h3, l3)
    rows.append(runway_row(30, 1, 0, 3, a3, [("02", 0, 0, 2, 7, 0, 0), ("20", 0, 0, 2, 12, 0, 1)]))
    rows.append(f"21 {ll(along(a1[0], h1, 300, 45 / 2 + 15 + 13.5))} 2 {h1:.2f} 3.00 05 PAPI-4L")
    rows.append(f"21 {ll(along(a1[1], h1 + 180, 300, 45 / 2 + 15 + 13.5))} 2 {h1 + 180:.2f} 3.00 23 PAPI-4L")
    rows.append("18 51.20100000 -1.30100000 4 BCN")
    rows.append("1300 51.20000000 -1.29900000 52.40 gate jets|turboprops Stand 1")
    rows.append("1201 51.19900000 -1.30000000 both 1 A1")
    rows.append("1202 1 2 twoway taxiway A")
    rows.append("1050 121900 Ground")
    rows.append("")
    # XBEZ: a seaplane base with a curved lit line (Bezier nodes).
    rows.append("16      5 0 0 XBEZ Bezier Water")
    rows.append("1302 datum_lat 51.30100000")
    rows.append("1302 datum_lon -1.39500000")
    rows.append("101 30.00 0 W1 51.30000000 -1.40000000 W2 51.30500000 -1.39000000")
    rows.append("18 51.30100000 -1.39900000 2 BCN")
    rows.append("120 Curved lead-in")
    rows.append("112 51.30200000 -1.39800000 51.30250000 -1.39700000 101")
    rows.append("116 51.30400000 -1.39600000 51.30420000 -1.39500000")
    rows.append("")
    rows.append("99")
    return rows


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    for name, rows in [("fixture_1000.dat", fixture_1000()), ("fixture_1200.dat", fixture_1200())]:
        eol = "\r\n" if rows[0] == "A" else "\n"  # 'A': written with CR LF line ends
        with open(f"{out}/{name}", "w", newline="") as f:
            f.write(eol.join(rows) + eol)


if __name__ == "__main__":
    main()
