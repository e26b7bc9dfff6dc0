"""Check the built site in headless Chromium with the network disabled, and screenshot every page.

Usage::

    python -m helpers.browser_check [SITE]      # default: site/

Serves SITE on 127.0.0.1 with ``http.server``, starts Debian's ``chromedriver`` and drives
``/usr/bin/chromium`` through the W3C WebDriver HTTP API with ``urllib`` alone (no Selenium,
no websocket client).  Every request to another host fails: the browser's only proxy is a
closed local port and every host name resolves to nothing.  For the index and every page it
asserts:

- math is typeset: no raw TeX (``$$``, ``$…$``, ``\\frac``, ``\\(``, ``_{``…) in the visible
  text outside code; as many ``<math>`` elements as the page's ``companion-formulas`` meta tag
  announces, each laid out with a non-zero box by the browser's MathML engine (``display:
  math``, fraction numerators above denominators);
- the math font loaded (the site's own STIX Math, or the reader's STIX Two Math);
- every ``<img>`` loaded (``naturalWidth > 0``), and as many as ``companion-figures`` announces;
- every resource came from the local server (nothing was fetched from elsewhere);
- every same-site link resolves (HTTP 200, and its ``#fragment`` exists), and the index
  links every page of the site.

It saves a full-page screenshot of each page to SITE/screenshots/NAME.png and prints the
paths.  Exit status 0 when every page passes, 1 otherwise, 2 when Chromium is missing.
"""

from __future__ import annotations

import base64
import functools
import http.server
import json
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import dataclass
from pathlib import Path

from helpers.site import raw_tex

ROOT = Path(__file__).resolve().parent.parent

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
WINDOW = (1280, 900)  # CSS pixels
MAX_SHOT_HEIGHT = 30000  # pixels: longer pages are cut in the screenshot (not in the checks)
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--hide-scrollbars",
         # the network is off: no proxy answers and no name resolves, loopback excepted
         "--proxy-server=http://127.0.0.1:9", "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1"]

# Runs in the page; returns what the assertions need.  Waits for every image to settle first.
PROBE = r"""
const done = arguments[arguments.length - 1];
Promise.all([...document.images].map(i => i.complete ? null :
    new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); })))
  .then(() => document.fonts.ready).then(() => {
  const skip = new Set(['SCRIPT', 'STYLE', 'PRE', 'CODE', 'MATH', 'TEMPLATE', 'NOSCRIPT']);
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const text = [];
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    let hidden = false;
    for (let a = n.parentElement; a; a = a.parentElement) {
      if (skip.has(a.tagName.toUpperCase())) { hidden = true; break; }
    }
    if (!hidden && n.parentElement.checkVisibility()) text.push(n.data);
  }
  const maths = [...document.querySelectorAll('math')];
  const badMath = maths.filter(m => {
    const r = m.getBoundingClientRect();
    return r.width === 0 || r.height === 0 || !getComputedStyle(m).display.includes('math');
  }).map(m => m.textContent.slice(0, 40));
  const badFrac = [...document.querySelectorAll('mfrac')].filter(f => f.children.length === 2 &&
      f.children[0].getBoundingClientRect().bottom > f.children[1].getBoundingClientRect().top + 1)
    .map(f => f.textContent.slice(0, 40));
  const meta = name => { const m = document.querySelector(`meta[name="${name}"]`); return m ? +m.content : null; };
  done({
    title: document.title,
    text: text.join(' '),
    maths: maths.length, badMath, badFrac,
    expectedMaths: meta('companion-formulas'), expectedFigures: meta('companion-figures'),
    images: [...document.images].map(i => ({src: i.currentSrc || i.src, width: i.naturalWidth})),
    resources: performance.getEntriesByType('resource').map(e => e.name),
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    ids: [...document.querySelectorAll('[id]')].map(e => e.id),
    fonts: [...document.fonts].map(f => ({family: f.family, status: f.status})),
    height: Math.ceil(document.documentElement.scrollHeight),
  });
});
"""


class WebDriver:
    """The few W3C WebDriver calls this check needs, over plain HTTP."""

    def __init__(self, port: int, profile: str) -> None:
        self.base = f"http://127.0.0.1:{port}"
        caps = {"capabilities": {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {
            "binary": str(CHROMIUM), "args": FLAGS + [f"--user-data-dir={profile}",
                                                      f"--window-size={WINDOW[0]},{WINDOW[1]}"]}}}}
        self.session = self._call("POST", "/session", caps)["sessionId"]

    def _call(self, method: str, path: str, body: dict | None = None):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(self.base + path, data=data, method=method,
                                         headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=120) as response:
                return json.load(response)["value"]
        except urllib.error.HTTPError as exc:
            raise RuntimeError(f"webdriver {method} {path}: {exc.read().decode(errors='replace')[:500]}")

    def command(self, method: str, path: str, body: dict | None = None):
        return self._call(method, f"/session/{self.session}{path}", body)

    def open(self, url: str) -> None:
        self.command("POST", "/url", {"url": url})

    def run_async(self, script: str):
        return self.command("POST", "/execute/async", {"script": script, "args": []})

    def screenshot(self, path: Path, height: int) -> None:
        """A full-page PNG (cut at MAX_SHOT_HEIGHT), through Chromium's DevTools command."""
        clip = {"x": 0, "y": 0, "width": WINDOW[0], "height": min(height, MAX_SHOT_HEIGHT), "scale": 1}
        shot = self.command("POST", "/goog/cdp/execute", {"cmd": "Page.captureScreenshot", "params": {
            "format": "png", "captureBeyondViewport": True, "clip": clip}})
        path.write_bytes(base64.b64decode(shot["data"]))

    def quit(self) -> None:
        try:
            self.command("DELETE", "")
        except (RuntimeError, OSError):
            pass


@dataclass(frozen=True)
class Report:
    """What the check found on one page: its ``problems`` (none when it passed) and its screenshot."""

    page: str
    problems: tuple[str, ...]
    screenshot: Path


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve(site: Path) -> http.server.ThreadingHTTPServer:
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args) -> None:
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(site)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def _status(url: str) -> int:
    try:
        with urllib.request.urlopen(urllib.request.Request(url, method="HEAD"), timeout=30) as response:
            return response.status
    except urllib.error.HTTPError as exc:
        return exc.code


def check_page(driver: WebDriver, origin: str, name: str, shot: Path) -> tuple[list[str], dict]:
    """Open ``name``, screenshot it to ``shot``, and return its problems and the probe's findings."""
    problems = []
    driver.open(f"{origin}/{name}")
    found = driver.run_async(PROBE)
    leftover = raw_tex(found["text"])
    if leftover:
        problems.append(f"raw TeX in the visible text: {leftover[:5]}")
    if found["expectedMaths"] is None:
        problems.append("no companion-formulas meta tag")
    elif found["maths"] != found["expectedMaths"]:
        problems.append(f"{found['maths']} <math> elements, expected {found['expectedMaths']}")
    if found["badMath"]:
        problems.append(f"math not laid out by the MathML engine: {found['badMath'][:3]}")
    if found["badFrac"]:
        problems.append(f"fractions not stacked: {found['badFrac'][:3]}")
    broken = [i["src"] for i in found["images"] if i["width"] == 0]
    if broken:
        problems.append(f"images that did not load: {broken}")
    if found["expectedFigures"] is not None and len(found["images"]) != found["expectedFigures"]:
        problems.append(f"{len(found['images'])} images, expected {found['expectedFigures']}")
    failed_fonts = [f["family"] for f in found["fonts"] if f["status"] == "error"]
    if failed_fonts:
        problems.append(f"fonts that did not load: {failed_fonts}")
    if found["maths"] and not any(f["status"] == "loaded" for f in found["fonts"]):
        problems.append("no math font loaded (the site's STIX Math should be)")
    foreign = [r for r in found["resources"] if not r.startswith(origin + "/")]
    if foreign:
        problems.append(f"resources from outside the site: {foreign[:3]}")
    driver.screenshot(shot, found["height"])
    return problems, found


def check_site(site: Path) -> list[Report]:
    """Check every page of the built ``site`` folder; one :class:`Report` per page."""
    site = Path(site).resolve()
    if not (site / "index.html").is_file():
        raise FileNotFoundError(f"no index.html in {site}: build the site first (python -m helpers.render)")
    shots = site / "screenshots"
    shots.mkdir(exist_ok=True)
    server = _serve(site)
    origin = f"http://127.0.0.1:{server.server_address[1]}"
    port = _free_port()
    driver_log = open(Path(tempfile.gettempdir()) / "browser_check_chromedriver.log", "w")
    chromedriver = subprocess.Popen([str(CHROMEDRIVER), f"--port={port}"], stdout=driver_log, stderr=driver_log)
    profile = tempfile.mkdtemp(prefix="browser-check-profile-")
    driver = None
    try:
        for _ in range(100):  # wait for chromedriver to listen
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/status", timeout=1)
                break
            except OSError:
                time.sleep(0.1)
        driver = WebDriver(port, profile)
        pages = ["index.html", *sorted(p.name for p in site.glob("*.html") if p.name != "index.html")]
        problems, ids, links = {}, {}, {}
        for name in pages:
            problems[name], found = check_page(driver, origin, name, shots / (Path(name).stem + ".png"))
            ids[name], links[name] = set(found["ids"]), found["links"]
        for name in pages:  # links, once every page's anchors are known
            for link in links[name]:
                if not link.startswith(origin + "/"):
                    continue  # external links are not followed offline
                parts = urllib.parse.urlsplit(link)
                target = parts.path.lstrip("/") or "index.html"
                if _status(f"{origin}/{target}") != 200:
                    problems[name].append(f"broken link: {target}")
                elif parts.fragment and target in ids and parts.fragment not in ids[target]:
                    problems[name].append(f"broken anchor: {target}#{parts.fragment}")
        linked = {urllib.parse.urlsplit(u).path.lstrip("/") for u in links["index.html"]}
        missing = [p for p in pages[1:] if p not in linked]
        if missing:
            problems["index.html"].append(f"pages not linked from the index: {missing}")
        if len(pages) == 1:
            problems["index.html"].append("the site has no notebook pages")
        return [Report(name, tuple(problems[name]), shots / (Path(name).stem + ".png")) for name in pages]
    finally:
        if driver is not None:
            driver.quit()
        chromedriver.terminate()
        try:
            chromedriver.wait(timeout=10)
        except subprocess.TimeoutExpired:
            chromedriver.kill()
        driver_log.close()
        server.shutdown()
        shutil.rmtree(profile, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    site = Path(args[0]) if args else ROOT / "site"
    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        print(f"browser check skipped: {CHROMIUM} or {CHROMEDRIVER} not installed "
              "(apt-get install chromium chromium-driver)")
        return 2
    reports = check_site(site)
    for report in reports:
        status = "ok  " if not report.problems else "FAIL"
        print(f"{status} {report.page:40s} screenshot: {report.screenshot}")
        for problem in report.problems:
            print(f"       - {problem}")
    failed = [r.page for r in reports if r.problems]
    if failed:
        print(f"browser check FAILED on {len(failed)} of {len(reports)} pages: {', '.join(failed)}")
        return 1
    print(f"browser check: all {len(reports)} pages OK (math typeset, figures loaded, links resolve, offline)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
