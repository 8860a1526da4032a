#!/usr/bin/env python3
"""The HTML pages in a real browser. The viewer: `ctap compare` writes the real-world page,
headless Chromium (SwiftShader WebGL) runs it for a few seconds of virtual time; the page must
have animated (frames drawn, the clock moved), logged no error, drawn a canvas that is not blank
(pixel variance of the screenshot's 3D view), and reference no network resource. The bench
report: `ctap bench --html` on two cases; the report loads without error, shows every run, and
links each run's viewer page, which exists and loads without error too.

    viewer_check.py CTAP_EXE OUT_DIR [CHROMIUM]
"""
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib


def png_pixels(path):
    """(width, height, rows of RGB(A) bytes) of an 8-bit RGB or RGBA PNG (what Chromium writes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and color in (2, 6), f"PNG depth {depth}, colour type {color}"
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = prev[i], prev[i - channels] if i >= channels else 0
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


def browse(flags, page):
    """The page's DOM after it ran, with no console error."""
    dom = subprocess.run(flags + ["--dump-dom", page], capture_output=True, text=True, timeout=120)
    console = [l for l in dom.stderr.splitlines() if "CONSOLE" in l]
    errors = [l for l in console if re.search(r"error|uncaught", l, re.I)]
    assert not errors, page + ": console errors:\n" + "\n".join(errors)
    title = re.search(r"<title>(.*?)</title>", dom.stdout, re.S).group(1)
    assert "error" not in title, title
    return dom.stdout


def variance_of(rows, channels, x0, x1, y0, y1):
    """Pixel variance of a screenshot's region (every 4th pixel and row)."""
    values = [row[x * channels + k] for row in rows[y0:y1:4] for x in range(x0, x1, 4) for k in range(3)]
    mean = sum(values) / len(values)
    return sum((v - mean) ** 2 for v in values) / len(values)


def check_report(ctap, out, flags):
    bench = out + "/bench"
    subprocess.run([ctap, "bench", "--count", "2", "--planners", "opt,ompl", "--html", "--out", bench],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    report = bench + "/report.html"
    assert not re.search(r'(src|href)="https?://', open(report, encoding="utf-8").read())
    dom = browse(flags, report)
    assert 'data-ready="1"' in dom, "the report's script did not run"
    links = re.findall(r'href="(viewer/[^"]+)"', dom)
    assert len(links) == 4, links
    for link in links:
        assert os.path.exists(bench + "/" + link), link
    frames = int(re.search(r'data-frames="(\d+)"', browse(flags, bench + "/" + links[0])).group(1))
    assert frames >= 2, frames
    shot = bench + "/report.png"
    subprocess.run(flags + [f"--screenshot={shot}", report], capture_output=True, timeout=120, check=True)
    width, height, channels, rows = png_pixels(shot)
    variance = variance_of(rows, channels, 0, width, 0, height)
    assert variance > 50, f"the report looks blank (pixel variance {variance:.1f})"
    print(f"report: 4 runs, each linked to its viewer page; pixel variance {variance:.0f}")


def main():
    ctap, out = sys.argv[1], sys.argv[2]
    chromium = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else shutil.which("chromium")
    if not chromium:
        sys.exit("viewer_check: needs chromium (Debian: sudo apt-get install chromium)")
    subprocess.run([ctap, "compare", "--no-png", "--planners", "opt,ompl", "--out", out],
                   check=True, stdout=subprocess.DEVNULL)
    page = out + "/index.html"
    html = open(page, encoding="utf-8").read()
    assert not re.search(r'(src|href)="https?://', html), "the page references a network resource"
    assert len(html) < 4_000_000, f"{len(html)} bytes"
    flags = [chromium, "--headless", "--no-sandbox", "--use-angle=swiftshader",
             "--enable-unsafe-swiftshader", "--window-size=1400,800", "--virtual-time-budget=4000",
             "--enable-logging=stderr", "--v=0"]
    dom = browse(flags, page)
    frames = int(re.search(r'data-frames="(\d+)"', dom).group(1))
    clock = re.search(r'id="clock">([0-9.]+) /', dom)
    assert frames >= 2 and clock and float(clock.group(1)) > 0, (frames, clock)
    # the planned motion (page.html#plan starts with "move as planned" on)
    planned = browse(flags, "file://" + os.path.abspath(page) + "#plan")
    assert int(re.search(r'data-frames="(\d+)"', planned).group(1)) >= 2
    shot = out + "/viewer.png"
    subprocess.run(flags + [f"--screenshot={shot}", page], capture_output=True, timeout=120, check=True)
    width, height, channels, rows = png_pixels(shot)
    variance = variance_of(rows, channels, 50, width - 450, 50, height - 100)
    assert variance > 50, f"the 3D view looks blank (pixel variance {variance:.1f})"
    print(f"viewer: {len(html)} bytes, {frames} frames, clock {clock.group(1)} s, "
          f"view pixel variance {variance:.0f}, no console errors")
    check_report(ctap, out, flags)


main()
