"""Check the built site in headless Chromium with the network disabled, and screenshot every page.

Usage (from the repository root, after ``python docs/build.py``)::

    python .ci/site_check.py [SITE]      # default: site/

Serves SITE on 127.0.0.1 with ``http.server``, starts Debian's ``chromedriver`` and drives
``/usr/bin/chromium`` through the W3C WebDriver HTTP API with ``urllib`` alone (no Selenium).
Every request to another host fails: the browser's only proxy is a closed local port and every host
name resolves to nothing.  For every page of the site (the index, the notebooks, the search page) it
asserts:

- math is typeset: no raw TeX (``$$``, ``$…$``, ``\\frac``, ``\\(``, ``_{``…) in the visible text of
  the article outside code; as many ``<math>`` elements in the article as the page's
  ``companion-formulas`` meta tag counts on Sphinx's document tree, each laid out with a non-zero box
  by the browser's MathML engine, fraction numerators above denominators;
- the math font loaded (the site's own STIX Math, or the reader's STIX Two Math), no font failed;
- every ``<img>`` loaded, and the article has as many as ``companion-figures`` counts;
- every resource came from the local server (nothing was fetched from elsewhere);
- every same-site link resolves (HTTP 200, and its ``#fragment`` exists), and the index reaches
  every notebook page.

Then it opens the site from ``file://`` (as a reader who double-clicks ``index.html``): a notebook page
must load its figures and its math font, and the search page must list the problem-1 page for
"Remez" and the problem-4 page for "RANSAC".

It saves a full-page screenshot of each page to SITE/screenshots/NAME.png (outside the site's pages)
and prints the paths.  Exit status 0 when everything passes, 1 otherwise, 2 when Chromium is missing.
"""

from __future__ import annotations

import base64
import functools
import http.server
import json
import re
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


ROOT = Path(__file__).resolve().parent.parent
_RAW_TEX = re.compile(r"\$\$|\$[^$]+\$|\\[A-Za-z]+|\\[()\[\]]|[_^]\{")
SEARCHES = {"Remez": "01_", "RANSAC": "04_"}  # a word, and the notebook page its search must list


def raw_tex(text: str) -> list[str]:
    """TeX source left in ``text`` (``$$``, ``$…$``, ``\\command``, ``\\(``, ``_{``…): the typesetting misses."""
    return [m.group(0)[:60] for m in _RAW_TEX.finditer(text)]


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
Promise.all([...document.images].map(i => { i.loading = 'eager'; return i.complete ? null :
    new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); }); }))
  .then(() => document.fonts.ready).then(() => {
  const article = document.querySelector('article.bd-article, div.bd-search-container') || document.body;
  const skip = new Set(['SCRIPT', 'STYLE', 'PRE', 'CODE', 'MATH', 'TEMPLATE', 'NOSCRIPT']);
  const walker = document.createTreeWalker(article, NodeFilter.SHOW_TEXT);
  const text = [];
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    let hidden = false;
    for (let a = n.parentElement; a; a = a.parentElement) {
      if (skip.has(a.tagName.toUpperCase())) { hidden = true; break; }
    }
    if (!hidden) text.push(n.data);
  }
  const maths = [...article.querySelectorAll('math')];
  // folded cells are laid out only when opened: open every <details> to measure, then fold them back
  const folded = [...document.querySelectorAll('details')].filter(d => !d.open);
  folded.forEach(d => d.open = true);
  const badMath = maths.filter(m => {
    const r = m.getBoundingClientRect();
    return r.width === 0 || r.height === 0 || !getComputedStyle(m).display.includes('math');
  }).map(m => m.textContent.slice(0, 40));
  const badFrac = [...article.querySelectorAll('mfrac')].filter(f => f.children.length === 2 &&
      f.children[0].getBoundingClientRect().bottom > f.children[1].getBoundingClientRect().top + 1)
    .map(f => f.textContent.slice(0, 40));
  const wide = [...article.querySelectorAll('table, img, div.math-display')].filter(e => {
    const r = e.getBoundingClientRect(), box = article.getBoundingClientRect();
    let scrolls = false;
    for (let a = e.parentElement; a && a !== article; a = a.parentElement) {
      if (['auto', 'scroll'].includes(getComputedStyle(a).overflowX)) { scrolls = true; break; }
    }
    return !scrolls && r.width > 0 && r.right > box.right + 2;
  }).map(e => e.tagName + ' ' + (e.textContent || e.src || '').slice(0, 40));
  folded.forEach(d => d.open = false);
  const meta = name => { const m = document.querySelector(`meta[name="${name}"]`); return m ? +m.content : null; };
  done({
    title: document.title,
    text: text.join(' '),
    maths: maths.length, badMath, badFrac, wide,
    expectedMaths: meta('companion-formulas'), expectedFigures: meta('companion-figures'),
    figures: article.querySelectorAll('img').length,
    images: [...document.images].map(i => ({src: i.currentSrc || i.src, width: i.naturalWidth})),
    resources: performance.getEntriesByType('resource').map(e => e.name),
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    ids: [...document.querySelectorAll('[id]')].map(e => e.id),
    fonts: [...document.fonts].map(f => ({family: f.family, status: f.status})),
    height: Math.ceil(document.documentElement.scrollHeight),
  });
});
"""

# Runs on the search page: waits (up to 20 s) for Sphinx's search to finish, returns the result links.
SEARCH_PROBE = r"""
const done = arguments[arguments.length - 1];
const started = Date.now();
(function poll() {
  const results = document.querySelectorAll('#search-results ul.search li a');
  const summary = document.querySelector('#search-results p.search-summary');
  if ((summary && summary.textContent.trim()) || Date.now() - started > 20000) {
    done({links: [...results].map(a => a.href), summary: summary ? summary.textContent : null});
  } else { setTimeout(poll, 100); }
})();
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



def site_pages(site: Path) -> list[str]:
    """The site's HTML pages, index first (not the theme's or Sphinx's own folders)."""
    pages = sorted(p.relative_to(site).as_posix() for p in site.rglob("*.html")
                   if not p.relative_to(site).parts[0].startswith(("_", "screenshots")))
    return ["index.html", *(p for p in pages if p != "index.html")]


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
        problems.append(f"{found['maths']} <math> elements in the article, expected {found['expectedMaths']}")
    if found["badMath"]:
        problems.append(f"math not laid out by the MathML engine: {found['badMath'][:3]}")
    if found["badFrac"]:
        problems.append(f"fractions not stacked: {found['badFrac'][:3]}")
    if found["wide"]:
        problems.append(f"cut off at the page's edge (neither fits nor scrolls): {found['wide'][:3]}")
    broken = [i["src"] for i in found["images"] if i["width"] == 0]
    if broken:
        problems.append(f"images that did not load: {broken}")
    if found["expectedFigures"] is not None and found["figures"] != found["expectedFigures"]:
        problems.append(f"{found['figures']} images in the article, expected {found['expectedFigures']}")
    problems += _font_problems(found)
    foreign = [r for r in found["resources"] if not r.startswith(origin + "/")]
    if foreign:
        problems.append(f"resources from outside the site: {foreign[:3]}")
    shot.parent.mkdir(parents=True, exist_ok=True)
    driver.screenshot(shot, found["height"])
    return problems, found


def _font_problems(found: dict) -> list[str]:
    problems = []
    failed_fonts = sorted({f["family"] for f in found["fonts"] if f["status"] == "error"})
    if failed_fonts:
        problems.append(f"fonts that did not load: {failed_fonts}")
    math_font = [f for f in found["fonts"] if f["family"].strip('"') == "Companion Math"]
    if found["maths"] and not any(f["status"] == "loaded" for f in math_font):
        problems.append("the math font did not load (the site's STIX Math should)")
    return problems


def check_from_disk(driver: WebDriver, site: Path, page: str, searches: dict[str, str]) -> list[str]:
    """Open ``page`` and the search from ``file://``: figures, math font, and the search results."""
    problems = []
    driver.open((site / page).as_uri())
    found = driver.run_async(PROBE)
    broken = [i["src"] for i in found["images"] if i["width"] == 0]
    if broken:
        problems.append(f"from disk: images that did not load: {broken[:3]}")
    problems += [f"from disk: {p}" for p in _font_problems(found)]
    for word, expected in searches.items():
        driver.open((site / "search.html").as_uri() + f"?q={urllib.parse.quote(word)}")
        result = driver.run_async(SEARCH_PROBE)
        pages = [urllib.parse.urlsplit(link).path.rpartition("/")[2] for link in result["links"]]
        if not any(p.startswith(expected) for p in pages):
            problems.append(f"from disk: searching {word!r} does not list the {expected}… page "
                            f"(found {pages[:5]}, {result['summary']!r})")
    return problems


class _Browser:
    """chromedriver + one Chromium session, stopped on exit."""

    def __enter__(self) -> WebDriver:
        port = _free_port()
        self.log = open(Path(tempfile.gettempdir()) / "site_check_chromedriver.log", "w")
        self.process = subprocess.Popen([str(CHROMEDRIVER), f"--port={port}"], stdout=self.log, stderr=self.log)
        self.profile = tempfile.mkdtemp(prefix="site-check-profile-")
        for _ in range(100):  # wait for chromedriver to listen
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/status", timeout=1)
                break
            except OSError:
                time.sleep(0.1)
        self.driver = WebDriver(port, self.profile)
        return self.driver

    def __exit__(self, *exc) -> None:
        self.driver.quit()
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        self.log.close()
        shutil.rmtree(self.profile, ignore_errors=True)


def check_site(site: Path, searches: dict[str, str] = SEARCHES) -> list[Report]:
    """Check every page of the built ``site`` folder; one :class:`Report` per page, then one for the
    reading from disk (``file://``), where searching each word of ``searches`` must list a page whose
    file name starts as the word's value says."""
    site = Path(site).resolve()
    if not (site / "index.html").is_file():
        raise FileNotFoundError(f"no index.html in {site}: build the site first (python docs/build.py)")
    shots = site / "screenshots"
    server = _serve(site)
    origin = f"http://127.0.0.1:{server.server_address[1]}"
    pages = site_pages(site)
    shot = {name: shots / (name[:-len(".html")].replace("/", "__") + ".png") for name in pages}
    try:
        with _Browser() as driver:
            problems, ids, links = {}, {}, {}
            for name in pages:
                problems[name], found = check_page(driver, origin, name, shot[name])
                ids[name], links[name] = set(found["ids"]), found["links"]
            notebooks = [p for p in pages if p.startswith("notebooks/")]
            disk = check_from_disk(driver, site, notebooks[0] if notebooks else "index.html", searches)
        for name in pages:  # links, once every page's anchors are known
            for link in dict.fromkeys(links[name]):
                if not link.startswith(origin + "/"):
                    continue  # external links are not followed offline
                parts = urllib.parse.urlsplit(link)
                target = urllib.parse.unquote(parts.path.lstrip("/")) or "index.html"
                if _status(f"{origin}/{urllib.parse.quote(target)}") != 200:
                    problems[name].append(f"broken link: {target}")
                elif parts.fragment and target in ids and urllib.parse.unquote(parts.fragment) not in ids[target]:
                    problems[name].append(f"broken anchor: {target}#{parts.fragment}")
    finally:
        server.shutdown()
    linked = {urllib.parse.urlsplit(u).path.lstrip("/") for u in links["index.html"]}
    missing = [p for p in notebooks if p not in linked]
    if missing:
        problems["index.html"].append(f"notebook pages not linked from the index: {missing}")
    if not notebooks:
        problems["index.html"].append("the site has no notebook pages")
    reports = [Report(name, tuple(problems[name]), shot[name]) for name in pages]
    return reports + [Report("(from file://)", tuple(disk), site / "search.html")]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    site = Path(args[0]) if args else ROOT / "site"
    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        print(f"site check skipped: {CHROMIUM} or {CHROMEDRIVER} not installed "
              "(apt-get install chromium chromium-driver)")
        return 2
    reports = check_site(site)
    for report in reports:
        status = "ok  " if not report.problems else "FAIL"
        print(f"{status} {report.page:45s} {report.screenshot}")
        for problem in report.problems:
            print(f"       - {problem}")
    failed = [r.page for r in reports if r.problems]
    if failed:
        print(f"site check FAILED on {len(failed)} of {len(reports)}: {', '.join(failed)}")
        return 1
    print(f"site check: all {len(reports) - 1} pages OK (math typeset, figures and fonts loaded, links "
          f"resolve, nothing fetched from outside) and the search works from file://")
    return 0


if __name__ == "__main__":
    sys.exit(main())
