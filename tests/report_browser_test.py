#!/usr/bin/env python3
"""The report page in a real browser: `stridemap report` pages (biped3d with every kind of --include
folder, the compass gait, the simplest walker, the kneed walker) are loaded by headless Chromium, driven through its
DevTools protocol over a pipe (--remote-debugging-pipe: no port, no websocket library, standard library
only). Each page must load with no console error or uncaught exception and no network request beyond the
file itself; every figure must have drawn (its canvas is not blank); the animation must advance (two
screenshots of it a moment apart differ). Screenshots go to OUT_DIR for a person to look at.

Usage: report_browser_test.py STRIDEMAP_BIN SOURCE_DIR [OUT_DIR]
Chromium: /usr/bin/chromium (Debian package `chromium`, in .ci/install-deps), or $CHROMIUM.
"""
import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--remote-debugging-pipe", "--window-size=1280,1800", "--hide-scrollbars", "--mute-audio"]


class Browser:
    """Chromium with the DevTools protocol on fds 3 (commands in) and 4 (replies out), NUL-separated JSON."""

    def __init__(self, exe, profile):
        to_r, self.to_w = os.pipe()
        self.from_r, from_w = os.pipe()
        # above 3 and 4 first, so that dup2 onto 3 and 4 in the child cannot clobber them
        hi_r, hi_w = fcntl.fcntl(to_r, fcntl.F_DUPFD, 10), fcntl.fcntl(from_w, fcntl.F_DUPFD, 10)
        os.close(to_r)
        os.close(from_w)

        def child():
            os.dup2(hi_r, 3)
            os.dup2(hi_w, 4)

        self.proc = subprocess.Popen([exe, *CHROMIUM_FLAGS, "--user-data-dir=" + profile, "about:blank"],
                                     preexec_fn=child, pass_fds=(3, 4), stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        os.close(hi_r)
        os.close(hi_w)
        self.buf = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            left = deadline - time.time()
            if left <= 0:
                raise TimeoutError("no reply from chromium")
            r, _, _ = select.select([self.from_r], [], [], left)
            if r:
                chunk = os.read(self.from_r, 1 << 20)
                if not chunk:
                    raise RuntimeError("chromium closed the DevTools pipe (exit %s)" % self.proc.poll())
                self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None, timeout=30):
        self.next_id += 1
        m = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            m["sessionId"] = session
        os.write(self.to_w, json.dumps(m).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            r = self._read_message(deadline)
            if r.get("id") == self.next_id:
                if "error" in r:
                    raise RuntimeError("%s: %s" % (method, r["error"]))
                return r.get("result", {})
            self.events.append(r)

    def wait_event(self, method, timeout=30):
        deadline = time.time() + timeout
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(i)
        while True:
            e = self._read_message(deadline)
            if e.get("method") == method:
                return e
            self.events.append(e)

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


# Every canvas: how many of a sample of its pixels differ from its top-left pixel (blank: none).
CANVAS_CHECK = """(() => Array.from(document.querySelectorAll('canvas')).map(c => {
  const g = c.getContext('2d'), d = g.getImageData(0, 0, c.width, c.height).data;
  let n = 0; const stride = 4 * 7;
  for (let i = 0; i < d.length; i += stride)
    if (d[i] !== d[0] || d[i + 1] !== d[1] || d[i + 2] !== d[2]) ++n;
  return {id: c.id, width: c.width, height: c.height, inked: n};
}))()"""


def check_page(browser, html, shots, name):
    failures = []
    t = browser.send("Target.createTarget", {"url": "about:blank"})
    s = browser.send("Target.attachToTarget", {"targetId": t["targetId"], "flatten": True})["sessionId"]
    for domain in ("Runtime", "Log", "Page", "Network"):
        browser.send(domain + ".enable", session=s)
    browser.send("Emulation.setDeviceMetricsOverride",
                 {"width": 1280, "height": 1800, "deviceScaleFactor": 1, "mobile": False}, session=s)
    url = "file://" + os.path.abspath(html)
    browser.send("Page.navigate", {"url": url}, session=s)
    browser.wait_event("Page.loadEventFired")
    time.sleep(1.0)
    figures = browser.send("Runtime.evaluate", {"expression": CANVAS_CHECK, "returnByValue": True},
                           session=s)["result"]["value"]
    own = browser.send("Runtime.evaluate", {"expression": "window.stridemapReport", "returnByValue": True},
                       session=s)["result"].get("value")
    if not own:
        failures.append("the page's script did not finish (window.stridemapReport unset)")
    if len(figures) < 4:
        failures.append("only %d canvases" % len(figures))
    for f in figures:
        if f["inked"] < 200:
            failures.append("figure %s is blank (%d inked samples)" % (f["id"] or "?", f["inked"]))
    rect = browser.send("Runtime.evaluate", {"expression": "(() => { const a = document.getElementById('animation'); "
                                             "if (!a) return null; const r = a.getBoundingClientRect(); "
                                             "return [r.x, r.y + window.scrollY, r.width, r.height]; })()",
                                             "returnByValue": True}, session=s)["result"].get("value")
    if not rect:
        failures.append("no animation on the page")
        rect = [0, 0, 1280, 800]
    clip = {"x": rect[0], "y": rect[1], "width": rect[2], "height": rect[3], "scale": 1}
    a = browser.send("Page.captureScreenshot", {"format": "png", "clip": clip}, session=s)["data"]
    time.sleep(0.6)
    b = browser.send("Page.captureScreenshot", {"format": "png", "clip": clip}, session=s)["data"]
    if a == b:
        failures.append("the animation did not advance (two screenshots 0.6 s apart are identical)")
    full = browser.send("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True}, session=s)["data"]
    os.makedirs(shots, exist_ok=True)
    for suffix, png in (("animation_1", a), ("animation_2", b), ("page", full)):
        with open(os.path.join(shots, "%s_%s.png" % (name, suffix)), "wb") as fh:
            fh.write(base64.b64decode(png))
    # console errors, uncaught exceptions, requests beyond the file itself
    for e in browser.events:
        m, p = e.get("method"), e.get("params", {})
        if e.get("sessionId") not in (None, s):
            continue
        if m == "Runtime.exceptionThrown":
            d = p["exceptionDetails"]
            failures.append("uncaught exception: %s" % d.get("exception", {}).get("description", d.get("text")))
        elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            failures.append("console.%s: %s" % (p["type"], " ".join(str(x.get("value", x.get("description")))
                                                                   for x in p.get("args", []))))
        elif m == "Log.entryAdded" and p["entry"]["level"] == "error":
            failures.append("console error: %s" % p["entry"]["text"])
        elif m == "Network.requestWillBeSent":
            u = p["request"]["url"]
            if u != url and not u.startswith("data:"):
                failures.append("network request beyond the page: %s" % u)
    browser.events.clear()
    browser.send("Target.closeTarget", {"targetId": t["targetId"]})
    return failures, figures


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    exe_sm, src = sys.argv[1], sys.argv[2]
    chromium = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    if not os.access(chromium, os.X_OK):
        print("FAIL: no chromium at %s (Debian package chromium, .ci/install-deps)" % chromium)
        return 1
    tmp = tempfile.mkdtemp(prefix="stridemap-browser-")
    shots = sys.argv[3] if len(sys.argv) > 3 else os.path.join(tmp, "shots")
    data = os.path.join(src, "data")

    def run(*args):
        r = subprocess.run([exe_sm, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise RuntimeError("stridemap %s: exit %d: %s" % (" ".join(args), r.returncode, r.stderr))

    cg = os.path.join(data, "compass_gait.yaml")
    run("continue", cg, "--param", "ground.slope", "--to", "0.09", "--switch-pd", "--out", tmp + "/cont")
    run("stability-map", cg, "--x", "ground.slope:0.03:0.09:5", "--y", "model.hip_mass:5:15:3", "--boundaries",
        "--out", tmp + "/smap")
    run("orbit-diagram", cg, "--param", "ground.slope", "--from", "0.07", "--to", "0.09", "--n", "9", "--out", tmp + "/orbit")
    run("robustness", cg, "--measure", "push_limit", "--out", tmp + "/rob")
    pages = {
        "biped3d": ["report", os.path.join(data, "controlled_spline.yaml"), "--out", tmp + "/r3d", "--include", tmp + "/cont",
                    "--include", tmp + "/smap", "--include", tmp + "/orbit", "--include", tmp + "/rob"],
        "compass_gait": ["report", cg, "--out", tmp + "/rcg"],
        "simplest_walker": ["report", os.path.join(data, "simplest_walker.yaml"), "--out", tmp + "/rsw"],
        # a described walker, drawn from its description (hip_position, swing contact)
        "kneed_walker": ["report", os.path.join(data, "kneed_walker.yaml"), "--out", tmp + "/rkw"],
    }
    browser = Browser(chromium, os.path.join(tmp, "profile"))
    passed = failed = 0
    try:
        browser.send("Target.setDiscoverTargets", {"discover": False})
        for name, args in pages.items():
            run(*args)
            html = os.path.join(args[args.index("--out") + 1], "report.html")
            t0 = time.time()
            failures, figures = check_page(browser, html, shots, name)
            for f in failures:
                print("FAIL %s: %s" % (name, f))
            if failures:
                failed += 1
            else:
                passed += 1
                print("ok %s: %d figures drew, animation advances, no console errors (%.1f s)"
                      % (name, len(figures), time.time() - t0))
    finally:
        browser.close()
        if len(sys.argv) <= 3:
            shutil.rmtree(tmp, ignore_errors=True)
    print("%d passed, %d failed; screenshots in %s" % (passed, failed, shots if len(sys.argv) > 3 else "(removed)"))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
