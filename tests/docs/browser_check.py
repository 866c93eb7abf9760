#!/usr/bin/env python3
"""Open every built page in headless Chromium and check that it renders (docs/build_html.sh):

    python3 tests/docs/browser_check.py OUTDIR SCREENSHOT_DIR

For each OUTDIR/*.html page, one headless Chromium (driven over the DevTools protocol on a pipe)
loads it from a file:// URL with no network and waits for the page's own script
(docs/template.html), which
writes its verdict into <div id="vr-check"> once MathJax has run: every <img> loaded, every formula typeset by
MathJax with no TeX error, no raw TeX ("\\(", "\\[", "$$") left in the text outside code, no
MathJax file that failed to load.  This script also checks the DOM itself for MathJax's
output and raw TeX.  The index and chapter 01 pages are saved as whole-page screenshots, and a copy of
chapter 01 without its images and MathJax must FAIL, so the check can fail.
Chromium missing is a failure, not a skip: apt-get install chromium (scripts/setup.sh).
"""
import base64
import glob
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-extensions", "--no-default-browser-check", "--hide-scrollbars",
                  "--remote-debugging-pipe"]
PAGE_TIMEOUT_S = 30          # for one page to load and MathJax to finish
SCREEN = (1000, 1400)        # screenshot size, CSS pixels


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    """Headless Chromium driven over the DevTools protocol on a pipe (fds 3 and 4): one start
    for all the pages, and no network port."""

    def __init__(self, executable):
        self.profile = tempfile.mkdtemp(prefix="vr-docs-chromium-")
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()

        def child_fds():  # in the child: the pipe's ends become fds 3 and 4, the only ones inherited
            high_r, high_w = os.dup(to_browser_r), os.dup(from_browser_w)
            os.dup2(high_r, 3)
            os.dup2(high_w, 4)

        env = dict(os.environ, DBUS_SESSION_BUS_ADDRESS="disabled:")
        self.process = subprocess.Popen([executable] + CHROMIUM_FLAGS + [f"--user-data-dir={self.profile}",
                                         "about:blank"], preexec_fn=child_fds, close_fds=False,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.buffer, self.next_id, self.events = b"", 0, []

    def send(self, method, params=None, session=None, timeout_s=PAGE_TIMEOUT_S):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout_s
        while True:
            for reply in self._read(deadline):
                if reply.get("id") == self.next_id:
                    if "error" in reply:
                        raise RuntimeError(f"{method}: {reply['error']}")
                    return reply.get("result", {})
                self.events.append(reply)

    def _read(self, deadline):
        while b"\0" not in self.buffer:
            if time.monotonic() > deadline:
                raise TimeoutError("chromium did not answer in time")
            chunk = os.read(self.from_browser, 1 << 16)
            if not chunk:
                raise RuntimeError("chromium closed the pipe (did it crash?)")
            self.buffer += chunk
        *messages, self.buffer = self.buffer.split(b"\0")
        return [json.loads(m) for m in messages if m]

    def open(self, url):
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        self.send("Emulation.setDeviceMetricsOverride", {"width": SCREEN[0], "height": SCREEN[1],
                                                         "deviceScaleFactor": 1, "mobile": False}, session)
        self.send("Page.navigate", {"url": url}, session)
        return target, session

    def evaluate(self, session, expression):
        result = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True}, session)
        return result.get("result", {}).get("value")

    def close(self):
        try:
            self.send("Browser.close", timeout_s=5)
        except (RuntimeError, TimeoutError, OSError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        for fd in (self.to_browser, self.from_browser):
            os.close(fd)
        shutil.rmtree(self.profile, ignore_errors=True)


def visible_text(dom):
    body = re.sub(r"(?is)<(script|style|pre|code)\b.*?</\1>", " ", dom)
    body = re.sub(r"(?is)<div id=\"vr-check\".*?</div>", " ", body)
    return html.unescape(re.sub(r"(?s)<[^>]+>", " ", body))


def check_page(browser, page, png=None):
    """(ok, line) for one page; with PNG, also save a screenshot of it there."""
    name = os.path.basename(page)
    target, session = browser.open("file://" + os.path.abspath(page))
    verdict, deadline = None, time.monotonic() + PAGE_TIMEOUT_S
    while time.monotonic() < deadline:
        verdict = browser.evaluate(session, "(document.getElementById('vr-check') || {}).textContent")
        if verdict and verdict != "pending":
            break
        time.sleep(0.1)
    if not verdict or verdict == "pending":
        browser.send("Target.closeTarget", {"targetId": target})
        return False, f"{name}: #vr-check never reported (not built from docs/template.html, or MathJax hung): {verdict}"
    dom = browser.evaluate(session, "document.documentElement.outerHTML")
    problems = [] if verdict.startswith("vr-check ok") else [verdict]
    source = open(page, encoding="utf-8").read()
    math_spans = len(re.findall(r'<span\s+class="math (?:inline|display)"', source))
    typeset = len(re.findall(r'class="[^"]*\bMathJax_CHTML\b', dom))
    if typeset < math_spans:
        problems.append(f"{typeset} MathJax_CHTML elements in the DOM for {math_spans} formulas")
    raw = re.findall(r"\\\(|\\\[|\$\$", visible_text(dom))
    if raw:
        problems.append(f"raw TeX left in the text: {raw[:3]}")
    line = f"{name}: {verdict}" + "".join(f"; {p}" for p in problems if p != verdict)
    if png:
        size = browser.send("Page.getLayoutMetrics", {}, session)["cssContentSize"]
        shot = browser.send("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True, "clip": {
            "x": 0, "y": 0, "width": SCREEN[0], "height": min(size["height"], 12000), "scale": 1}}, session)
        with open(png, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        line += f"; screenshot {png}"
    browser.send("Target.closeTarget", {"targetId": target})
    return not problems, line


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, shots = sys.argv[1], sys.argv[2]
    executable = chromium()
    if executable is None:
        print("FAIL: chromium is missing: apt-get install chromium (scripts/setup.sh installs it)")
        return 1
    pages = sorted(glob.glob(os.path.join(out, "*.html")))
    if not pages:
        print(f"FAIL: no pages in {out} (sh docs/build_html.sh {out})")
        return 1
    os.makedirs(shots, exist_ok=True)
    chapters = [p for p in pages if re.match(r"^[0-9][0-9]_", os.path.basename(p))]
    wanted = {"index.html": "index.png"}       # and the first chapter's page
    if chapters:
        wanted[os.path.basename(chapters[0])] = os.path.basename(chapters[0])[:-5] + ".png"

    browser = Browser(executable)
    try:
        results = [check_page(browser, p, os.path.join(shots, wanted[os.path.basename(p)])
                              if os.path.basename(p) in wanted else None) for p in pages]
        # The negative case: chapter 01 alone, without its images and MathJax beside it.
        negative_result = None
        if chapters:
            with tempfile.TemporaryDirectory() as broken_dir:
                broken = os.path.join(broken_dir, os.path.basename(chapters[0]))
                shutil.copy(chapters[0], broken)
                negative_result = check_page(browser, broken)
    except (RuntimeError, TimeoutError, OSError) as e:
        print(f"FAIL: chromium: {e}")
        return 1
    finally:
        browser.close()

    failures = 0
    for ok, line in results:
        print(("ok   " if ok else "FAIL ") + line)
        failures += not ok
    if negative_result is not None:
        caught = not negative_result[0] and re.search(r"images 0/[1-9]", negative_result[1]) \
            and re.search(r"math 0/[1-9]", negative_result[1])
        print(("ok   " if caught else "FAIL ") + "a page without its images and MathJax is caught: "
              + negative_result[1])
        failures += not caught
    print(f"browser check: {len(pages)} pages, {failures} failure(s); screenshots in {shots}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
