"""Check the built site in headless Chromium (Selenium 4, Debian's chromedriver) with the network off.

Usage (from the repository root, after ``sphinx-build -W docs site``)::

    python .ci/site_check.py [SITE]      # default: site/

Every page is opened from ``file://`` at 1280 × 800, as a reader who double-clicks ``index.html``; every
request to another host fails (the only proxy is a closed local port).  On each page: no raw TeX
(``$$``, ``$…$``, ``\\frac``, ``_{``…) in the visible text outside code; every ``<math>`` laid out by the
browser's MathML engine and the site's math font loaded; every image loaded; no table, image or formula
wider than the column it sits in; nothing fetched from outside the site; every link to the site resolves
(the file, and its ``#fragment``).  The search page must list problem 1 for "Remez" and problem 4 for
"RANSAC".  A full-page screenshot of each page goes to SITE/screenshots/.  Exit status 0 when everything
passes, 1 otherwise, 2 when Chromium is missing.
"""

from __future__ import annotations

import re
import sys
import tempfile
import urllib.parse
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service

CHROMIUM, CHROMEDRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")
RAW_TEX = re.compile(r"\$\$|\$[^$\s][^$]*\$|\\[A-Za-z]+|\\[()\[\]]|[_^]\{")
SEARCHES = {"Remez": "01_", "RANSAC": "04_"}  # a word, and the page its search must list

# Runs in the page; waits for images and fonts, opens folded cells to measure, returns the findings.
PROBE = r"""
const done = arguments[arguments.length - 1];
Promise.all([...document.images].map(i => { i.loading = 'eager'; return i.complete ? null :
    new Promise(r => { i.onload = i.onerror = r; }); })).then(() => document.fonts.ready).then(() => {
  const article = document.querySelector('article.bd-article') || document.body;
  document.querySelectorAll('details').forEach(d => d.open = true);
  const walker = document.createTreeWalker(article, NodeFilter.SHOW_TEXT), text = [];
  for (let n = walker.nextNode(); n; n = walker.nextNode())
    if (!n.parentElement.closest('script, style, pre, code, math')) text.push(n.data);
  const box = e => e.getBoundingClientRect();
  done({
    text: text.join(' '),
    maths: article.querySelectorAll('math').length,
    badMath: [...article.querySelectorAll('math')].filter(m => box(m).width === 0 || box(m).height === 0)
      .map(m => m.textContent.slice(0, 40)),
    wide: [...article.querySelectorAll('table, img, div.math-display > math')]
      .filter(e => box(e).width > 0 && e.parentElement && box(e).width > e.parentElement.clientWidth + 2)
      .map(e => e.tagName + ' ' + (e.textContent || e.src).slice(0, 40)),
    brokenImages: [...document.images].filter(i => i.naturalWidth === 0).map(i => i.src),
    resources: performance.getEntriesByType('resource').map(e => e.name),
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    ids: [...document.querySelectorAll('[id]')].map(e => e.id),
    mathFont: [...document.fonts].some(f => f.family.replace(/"/g, '') === 'Companion Math' && f.status === 'loaded'),
    height: document.documentElement.scrollHeight,
  });
});
"""
SEARCH_PROBE = r"""
const done = arguments[arguments.length - 1], started = Date.now();
(function poll() {
  const summary = document.querySelector('#search-results p.search-summary');
  if ((summary && summary.textContent.trim()) || Date.now() - started > 20000)
    done([...document.querySelectorAll('#search-results ul.search li a')].map(a => a.href));
  else setTimeout(poll, 100);
})();
"""


def browser() -> webdriver.Chrome:
    options = Options()
    options.binary_location = str(CHROMIUM)
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--hide-scrollbars",
                 "--window-size=1280,800", "--proxy-server=http://127.0.0.1:9", "--allow-file-access-from-files",
                 "--host-resolver-rules=MAP * ~NOTFOUND", f"--user-data-dir={tempfile.mkdtemp(prefix='site-check-')}"):
        options.add_argument(flag)
    return webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)


def check_page(driver: webdriver.Chrome, site: Path, page: Path) -> tuple[list[str], dict]:
    """Open ``page``, screenshot it, and return its problems and the probe's findings."""
    driver.get(page.as_uri())
    found = driver.execute_async_script(PROBE)
    problems = []
    if RAW_TEX.search(found["text"]):
        problems.append(f"raw TeX in the visible text: {RAW_TEX.findall(found['text'])[:5]}")
    if found["badMath"]:
        problems.append(f"math not laid out: {found['badMath'][:3]}")
    if found["maths"] and not found["mathFont"]:
        problems.append("the math font did not load")
    if found["wide"]:
        problems.append(f"wider than its column: {found['wide'][:3]}")
    if found["brokenImages"]:
        problems.append(f"images that did not load: {found['brokenImages'][:3]}")
    foreign = [r for r in found["resources"] if not r.startswith(site.as_uri())]
    if foreign:
        problems.append(f"fetched from outside the site: {foreign[:3]}")
    shot = site / "screenshots" / (page.relative_to(site).with_suffix(".png").as_posix().replace("/", "__"))
    shot.parent.mkdir(exist_ok=True)
    driver.set_window_size(1280, min(found["height"], 30000))
    shot.write_bytes(driver.get_screenshot_as_png())
    driver.set_window_size(1280, 800)
    return problems, found


def broken_links(site: Path, found: dict, ids: dict[Path, set[str]]) -> list[str]:
    """The links of a page that point into the site at a missing file or a missing ``#fragment``."""
    broken = []
    for link in dict.fromkeys(found["links"]):
        parts = urllib.parse.urlsplit(link)
        if parts.scheme != "file":
            continue  # external links are not followed offline
        target = Path(urllib.parse.unquote(parts.path))
        if not target.exists():
            broken.append(f"broken link: {target}")
        elif parts.fragment and target in ids and urllib.parse.unquote(parts.fragment) not in ids[target]:
            broken.append(f"broken anchor: {target.name}#{parts.fragment}")
    return broken


def check_site(site: Path, searches: dict[str, str] = SEARCHES) -> dict[str, list[str]]:
    """The problems of every page of ``site`` (none when it passes), and of its search: searching each word
    of ``searches`` must list a page whose file name starts as the word's value says."""
    pages = sorted(p for p in site.rglob("*.html") if p.relative_to(site).parts[0] not in ("_static", "_sources"))
    driver = browser()
    try:
        problems, findings = {}, {}
        for page in pages:
            problems[page], findings[page] = check_page(driver, site, page)
        ids = {page: set(f["ids"]) for page, f in findings.items()}
        for page in pages:
            problems[page] += broken_links(site, findings[page], ids)
        for word, expected in searches.items():
            driver.get((site / "search.html").as_uri() + f"?q={word}")
            listed = [urllib.parse.urlsplit(link).path.rpartition("/")[2] for link in driver.execute_async_script(SEARCH_PROBE)]
            if not any(name.startswith(expected) for name in listed):
                problems[site / "search.html"].append(f"searching {word!r} does not list {expected}… (found {listed[:5]})")
    finally:
        driver.quit()
    return {page.relative_to(site).as_posix(): found for page, found in problems.items()}


def main(argv: list[str]) -> int:
    site = Path(argv[0] if argv else "site").resolve()
    if not (CHROMIUM.exists() and CHROMEDRIVER.exists()):
        print(f"site check skipped: {CHROMIUM} or {CHROMEDRIVER} missing (apt-get install chromium chromium-driver)")
        return 2
    if not (site / "index.html").is_file():
        print(f"site check: no index.html in {site}: build the site first (sphinx-build -W docs site)")
        return 1
    problems = check_site(site)
    for page, found in problems.items():
        print(f"{'FAIL' if found else 'ok  '} {page}" + "".join(f"\n       - {p}" for p in found))
    failed = [page for page, found in problems.items() if found]
    print(f"site check: {len(problems) - len(failed)} of {len(problems)} pages pass; screenshots in {site / 'screenshots'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
