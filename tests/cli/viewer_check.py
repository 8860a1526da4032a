#!/usr/bin/env python3
"""The HTML pages in a real browser. The viewer: `ctap compare` writes the real-world page,
headless Chromium (SwiftShader WebGL, driven over the DevTools pipe) opens it; the page must
animate (five frames drawn and the clock moved, waited for up to two minutes), log no error, drawn a canvas that is not blank
(pixel variance of the screenshot's 3D view), and reference no network resource. The bench
report: `ctap bench --html` on two cases; the report loads without error, shows every run, and
links each run's viewer page, which exists; the first one animates without error too.

    viewer_check.py CTAP_EXE OUT_DIR [CHROMIUM]
"""
import base64
import json
import os
import re
import select
import signal
import shutil
import struct
import subprocess
import sys
import tempfile
import time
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


class Browser:
    """Headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe:
    JSON messages ended by NUL, read on fd 3, written on fd 4). The checks wait for the page's
    own state (frames drawn, script done) with a deadline, instead of a virtual-time budget whose
    frame count depends on how loaded the machine is."""

    def __init__(self, chromium, profile, flags=()):
        to_read, self.to_write = os.pipe()
        self.from_read, from_write = os.pipe()

        def child():  # copies first: a pipe end may already be fd 3 or 4 (and close on exec)
            read, write = os.dup(to_read), os.dup(from_write)
            os.dup2(read, 3)
            os.dup2(write, 4)

        self.proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
             "--remote-debugging-pipe", f"--user-data-dir={profile}", "--no-first-run", *flags, "about:blank"],
            preexec_fn=child, close_fds=False, start_new_session=True, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        os.close(to_read)
        os.close(from_write)
        self.pending, self.events, self.last_id = b"", [], 0

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
            self.proc.wait(timeout=10)
        except Exception:
            pass
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)  # the renderer and GPU processes too
        except ProcessLookupError:
            pass
        self.proc.wait()
        os.close(self.to_write)
        os.close(self.from_read)

    def _receive(self, deadline):
        while b"\0" not in self.pending:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.from_read], [], [], left)[0]:
                raise TimeoutError("chromium did not answer in time")
            chunk = os.read(self.from_read, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium exited")
            self.pending += chunk
        message, self.pending = self.pending.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, params=None, session=None, timeout=60):
        self.last_id += 1
        message = {"id": self.last_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_write, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._receive(deadline)
            if reply.get("id") == self.last_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]
            self.events.append(reply)

    def open(self, url, width=1400, height=800):
        """A new tab showing url, with the console and exceptions recorded; its session id."""
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Runtime", "Log", "Page"):
            self.call(domain + ".enable", session=session)
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False}, session)
        self.call("Page.navigate", {"url": url}, session)
        return session

    def wait_for(self, session, condition, timeout=120):
        """Evaluates the JavaScript condition every 50 ms until it is true (or fails at the deadline)."""
        script = f"""new Promise((done, fail) => {{
            const end = Date.now() + {timeout * 1000};
            const poll = () => {{ try {{ if ({condition}) return done(true); }} catch (e) {{}}
                                  if (Date.now() > end) return fail(new Error("timed out")); setTimeout(poll, 50); }};
            poll(); }})"""
        reply = self.call("Runtime.evaluate", {"expression": script, "awaitPromise": True}, session, timeout + 30)
        assert "exceptionDetails" not in reply, f"waited {timeout} s for {condition}"

    def evaluate(self, session, expression):
        return self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True},
                         session)["result"]["value"]

    def screenshot(self, session, path):
        data = self.call("Page.captureScreenshot", {"format": "png"}, session)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def errors(self, session):
        """The console errors and uncaught exceptions the tab logged so far."""
        found = []
        for event in self.events:
            if event.get("sessionId") != session:
                continue
            method, params = event.get("method"), event.get("params", {})
            if method == "Runtime.exceptionThrown":
                found.append(json.dumps(params["exceptionDetails"])[:400])
            elif method == "Runtime.consoleAPICalled" and params.get("type") == "error":
                found.append(json.dumps(params.get("args"))[:400])
            elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
                found.append(params["entry"].get("text", "")[:400])
        return found


def browse(browser, page, condition):
    """Opens page, waits until condition holds, and returns (session, DOM) with no console error."""
    url = page if page.startswith("file://") else "file://" + os.path.abspath(page)
    session = browser.open(url)
    browser.wait_for(session, condition)
    dom = browser.evaluate(session, "document.documentElement.outerHTML")
    errors = browser.errors(session)
    assert not errors, page + ": console errors:\n" + "\n".join(errors)
    title = re.search(r"<title>(.*?)</title>", dom, re.S).group(1)
    assert "error" not in title, title
    return session, dom


# the viewer has drawn a few frames and its clock has moved
ANIMATED = "+document.body.dataset.frames >= 5 && parseFloat(document.getElementById('clock').textContent) > 0"


def variance_of(rows, channels, x0, x1, y0, y1):
    """Pixel variance of a screenshot's region (every 4th pixel and row)."""
    values = [row[x * channels + k] for row in rows[y0:y1:4] for x in range(x0, x1, 4) for k in range(3)]
    mean = sum(values) / len(values)
    return sum((v - mean) ** 2 for v in values) / len(values)


def check_report(ctap, out, browser):
    bench = out + "/bench"
    subprocess.run([ctap, "bench", "--count", "2", "--planners", "opt,ompl", "--html", "--out", bench],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    report = bench + "/report.html"
    assert not re.search(r'(src|href)="https?://', open(report, encoding="utf-8").read())
    session, dom = browse(browser, report, "document.body.dataset.ready === '1'")
    links = re.findall(r'href="(viewer/[^"]+)"', dom)
    assert len(links) == 4, links
    for link in links:
        assert os.path.exists(bench + "/" + link), link
    shot = bench + "/report.png"
    browser.screenshot(session, shot)
    width, height, channels, rows = png_pixels(shot)
    variance = variance_of(rows, channels, 0, width, 0, height)
    assert variance > 50, f"the report looks blank (pixel variance {variance:.1f})"
    browse(browser, bench + "/" + links[0], ANIMATED)
    print(f"report: 4 runs, each linked to its viewer page (the first animates); pixel variance {variance:.0f}")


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
    with tempfile.TemporaryDirectory(ignore_cleanup_errors=True) as profile:
        browser = Browser(chromium, profile)
        try:
            session, dom = browse(browser, page, ANIMATED)
            frames = int(re.search(r'data-frames="(\d+)"', dom).group(1))
            clock = re.search(r'id="clock">([0-9.]+) /', dom).group(1)
            shot = out + "/viewer.png"
            browser.screenshot(session, shot)
            width, height, channels, rows = png_pixels(shot)
            variance = variance_of(rows, channels, 50, width - 450, 50, height - 100)
            assert variance > 50, f"the 3D view looks blank (pixel variance {variance:.1f})"
            # the planned motion (page.html#plan starts with "move as planned" on)
            browse(browser, "file://" + os.path.abspath(page) + "#plan", ANIMATED)
            print(f"viewer: {len(html)} bytes, {frames} frames, clock {clock} s, "
                  f"view pixel variance {variance:.0f}, no console errors")
            check_report(ctap, out, browser)
        finally:
            browser.close()
    # a browser without WebGL: a message where the 3D view would be, not a blank canvas
    with tempfile.TemporaryDirectory(ignore_cleanup_errors=True) as profile:
        browser = Browser(chromium, profile, ["--disable-webgl", "--disable-3d-apis"])
        try:
            session, dom = browse(browser, page, "document.body.dataset.webgl === 'none'")
            assert "No 3D view: this browser offers no WebGL" in dom
            print("viewer without WebGL: says so")
        finally:
            browser.close()


main()
