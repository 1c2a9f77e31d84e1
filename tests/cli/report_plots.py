#!/usr/bin/env python3
"""Checks a screenshot of a caligo HTML report: every plot the page declares drew.

Usage: report_plots.py REPORT.html SCREENSHOT.png

Each plot is an <svg class="plot" data-signature="#rrggbb"> with a band of that colour across its
top. For each one the screenshot must show the band (most of its 900 x 8 pixels) and, inside
the plot's axes (80 px from its left, 250 px from its right, 40 px from its top and 56 px from its
bottom: emulator/src/report.cpp), data: at least 40 pixels of saturated colour (reference lines
and grid are grey).
Exit 0 when all plots drew, 1 otherwise (naming the plot), 2 on unreadable input.
"""
import re
import struct
import sys
import zlib


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG file")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace != 0:
                raise ValueError(f"{path}: only 8-bit RGB/RGBA, non-interlaced")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, channels, rows


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    html = open(sys.argv[1], encoding="utf-8").read()
    signatures = re.findall(r'<svg class="plot" data-signature="#([0-9a-f]{6})"', html)
    if not signatures:
        print("report_plots: the report declares no plot")
        return 1
    if len(set(signatures)) != len(signatures):
        print("report_plots: two plots share a signature colour")
        return 1
    w, h, ch, rows = read_png(sys.argv[2])
    bad = 0
    for k, sig in enumerate(signatures):
        colour = bytes.fromhex(sig)
        band = [(x, y) for y in range(h) for x in range(0, w)
                if rows[y][x * ch:x * ch + 3] == colour]
        if len(band) < 0.8 * 900 * 8:
            print(f"plot {k} (#{sig}): its band shows {len(band)} pixels; it did not draw")
            bad += 1
            continue
        x0 = min(x for x, _ in band)
        x1 = max(x for x, _ in band)
        y0 = max(y for _, y in band) + 1
        data = 0
        for y in range(y0 + 32, min(h, y0 + 380 - 56 - 8)):
            row = rows[y]
            for x in range(x0 + 80, x1 + 1 - 250):
                r, g, b = row[x * ch], row[x * ch + 1], row[x * ch + 2]
                if max(r, g, b) - min(r, g, b) > 60 and bytes((r, g, b)) != colour:
                    data += 1
        if data < 40:
            print(f"plot {k} (#{sig}): {data} coloured pixels of data; it is blank")
            bad += 1
        else:
            print(f"plot {k} (#{sig}): drew ({data} coloured pixels of data)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
