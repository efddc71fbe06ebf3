"""The course as a website (tools/build_site.py), read in Debian's Chromium the way a visitor reads it.

The site is built into a temporary folder and served from 127.0.0.1; the browser crawls every
page reachable from the index and checks: every internal link, anchor, image and resource
answers; every formula is typeset by the MathJax the site serves itself (no request leaves
127.0.0.1); every figure and GIF of a notebook is on its page; the navigation is in chapter
order; each notebook page launches that notebook in Colab and Binder. Two screenshots go to
test-artifacts/site/.
"""

import functools
import http.server
import os
import re
import sys
import threading
from pathlib import Path
from urllib.parse import urldefrag, urlparse

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import build_notebooks as build  # noqa: E402
import build_site  # noqa: E402

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run"]
ARTIFACTS = ROOT / "test-artifacts" / "site"
PAGES = [rel for rels in build_site.pages().values() for rel in rels]

# Waits for MathJax's first typesetting on a page that has math (15 s at most for it to load).
TYPESET = """async () => {
  if (!document.querySelector('.math')) return 'no math';
  for (let i = 0; i < 300 && !(window.MathJax && MathJax.startup && MathJax.startup.promise); i++)
    await new Promise(r => setTimeout(r, 50));
  if (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) return 'MathJax never loaded';
  await MathJax.startup.promise;
  await document.fonts.ready;  // MathJax's own fonts, fetched once it has typeset
  return 'typeset';
}"""
# What a visitor sees of a page: links, images, anchors, formulas and the text around them.
INSPECT = """() => {
  const article = document.querySelector('article') || document.body;
  const prose = article.cloneNode(true);
  prose.querySelectorAll('pre, code, script, style, mjx-container, .math').forEach(e => e.remove());
  return {
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    images: [...document.images].map(i => ({src: i.currentSrc || i.src, ok: i.complete && i.naturalWidth > 0,
                                            inArticle: article.contains(i)})),
    ids: [...document.querySelectorAll('[id], a[name]')].map(e => e.id || e.getAttribute('name')),
    math: [...article.querySelectorAll('.math')].map(m => ({tex: m.textContent.slice(0, 80),
                                                            rendered: !!m.querySelector('mjx-container')})),
    nav: [...document.querySelectorAll('nav.bd-docs-nav a')].map(a => a.href),
    prose: prose.innerText,
  };
}"""

if not CHROMIUM.exists():
    if os.environ.get("CI"):
        raise RuntimeError("CI needs /usr/bin/chromium: .ci/run installs Debian's chromium package")
    pytest.skip("needs Debian's chromium at /usr/bin/chromium (apt-get install chromium)",
                allow_module_level=True)


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The site, built fresh and served from 127.0.0.1 on a free port."""
    out = build_site.build_site(tmp_path_factory.mktemp("site") / "html")
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                             functools.partial(QuietHandler, directory=str(out)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield {"url": f"http://127.0.0.1:{server.server_address[1]}/", "out": out}
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture(scope="module")
def crawl(site):
    """Every page reachable from the index: what the browser saw, and every request that failed."""
    from playwright.sync_api import sync_playwright

    base, seen, queue, failures, outside = site["url"], {}, [site["url"] + "index.html"], [], []

    def route(route):
        if urlparse(route.request.url).hostname == "127.0.0.1":
            route.continue_()
        else:
            outside.append(route.request.url)
            route.abort()

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_FLAGS)
        try:
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.route("**/*", route)
            page.on("response", lambda r: r.status >= 400 and failures.append(f"{r.status} {r.url}"))
            page.on("requestfailed", lambda r: urlparse(r.url).hostname == "127.0.0.1"
                    and failures.append(f"failed {r.url}"))
            while queue:
                url = queue.pop(0)
                if url in seen:
                    continue
                response = page.goto(url, wait_until="load")
                assert response.ok, f"{url}: {response.status}"
                typeset = page.evaluate(TYPESET)
                seen[url] = {**page.evaluate(INSPECT), "typeset": typeset}
                for link in seen[url]["links"]:
                    target = urldefrag(link).url
                    if target.startswith(base) and target.endswith(".html") and target not in seen:
                        queue.append(target)
                shot = {"notebooks/05_training.html": "05_training_update_rule.png",
                        "notebooks/06_evaluation.html": "06_evaluation_gif.png"}.get(url[len(base):])
                if shot:
                    anchor = page.locator("article .math, article img[src$='.gif']").last
                    anchor.scroll_into_view_if_needed()
                    ARTIFACTS.mkdir(parents=True, exist_ok=True)
                    page.screenshot(path=str(ARTIFACTS / shot))
            others = {}  # internal links that are not pages: downloads, sources
            for info in seen.values():
                for link in info["links"]:
                    target = urldefrag(link).url
                    if target.startswith(base) and target not in seen and target not in others:
                        others[target] = page.request.get(target).status
        finally:
            browser.close()
    return {"base": base, "pages": seen, "failures": failures, "outside": outside, "others": others}


def url_of(crawl, rel):
    return crawl["base"] + rel.with_suffix(".html").as_posix()


def test_every_lesson_and_exercise_is_a_page_reached_from_the_index(crawl):
    assert PAGES and {p.parts[0] for p in PAGES} == {"notebooks", "exercises"}
    missing = [rel for rel in PAGES if url_of(crawl, rel) not in crawl["pages"]]
    assert not missing


def test_no_broken_internal_link_anchor_image_or_resource(crawl):
    pages, base = crawl["pages"], crawl["base"]
    assert not crawl["failures"], crawl["failures"]
    assert not [f"{t} {s}" for t, s in crawl["others"].items() if s != 200]
    for url, info in pages.items():
        broken = [i["src"] for i in info["images"] if not i["ok"]]
        assert not broken, f"{url}: broken images {broken}"
        for link in info["links"]:
            target, fragment = urldefrag(link)
            if target.startswith(base) and fragment and target in pages:
                assert fragment in pages[target]["ids"], f"{url}: no #{fragment} on {target}"


def test_nothing_is_fetched_from_outside_the_site(crawl):
    assert crawl["outside"] == [], "the site must serve its own scripts, fonts and images"


def test_every_formula_is_typeset_and_no_raw_tex_is_left(crawl):
    pages_with_math = 0
    for url, info in crawl["pages"].items():
        assert info["typeset"] == ("typeset" if info["math"] else "no math"), url
        not_rendered = [m["tex"] for m in info["math"] if not m["rendered"]]
        assert not not_rendered, f"{url}: {not_rendered}"
        assert not re.search(r"\$[^$\n]+\$|\\(frac|leftarrow|max_|alpha|gamma|varepsilon|text\{)",
                             info["prose"]), f"{url}: raw TeX in the text"
        pages_with_math += bool(info["math"])
    chapter_4 = crawl["pages"][url_of(crawl, Path("notebooks/05_training.ipynb"))]
    assert chapter_4["typeset"] == "typeset" and len(chapter_4["math"]) >= 3
    assert pages_with_math >= 4


@pytest.mark.parametrize("rel", PAGES, ids=str)
def test_every_figure_and_gif_of_the_notebook_is_on_its_page(crawl, rel):
    nb = nbformat.read(ROOT / rel, as_version=4)
    kinds = [k for c in nb.cells for o in c.get("outputs", []) for k in o.get("data", {})
             if k in ("image/png", "image/gif")]
    shown = [i["src"] for i in crawl["pages"][url_of(crawl, rel)]["images"]
             if i["inArticle"] and "/_images/" in i["src"]]
    assert len(shown) == len(kinds)
    assert sum(s.endswith(".gif") for s in shown) == kinds.count("image/gif")


def test_a_widget_is_a_note_on_the_page_not_its_text_repr(crawl):
    with_widgets = [rel for rel in PAGES if "widget-view+json" in (ROOT / rel).read_text()]
    assert with_widgets
    for rel in with_widgets:
        prose = crawl["pages"][url_of(crawl, rel)]["prose"]
        assert "A live widget runs here" in prose
    for info in crawl["pages"].values():
        assert not re.search(r"(interactive|VBox|HBox)\(children=", info["prose"])


def test_the_navigation_is_in_chapter_order(crawl):
    index = crawl["pages"][crawl["base"] + "index.html"]
    nav = [urldefrag(link).url for link in index["nav"]]
    assert nav == [url_of(crawl, rel) for rel in PAGES]
    lessons = [rel.name for rel in PAGES if rel.parts[0] == "notebooks"]
    assert lessons[0].startswith("01_") and lessons == sorted(lessons)


@pytest.mark.parametrize("rel", PAGES, ids=str)
def test_each_notebook_page_launches_itself_in_colab_and_binder(crawl, rel):
    links = crawl["pages"][url_of(crawl, rel)]["links"]
    assert build.colab_url(rel) in links
    binder = f"https://mybinder.org/v2/gh/{build.REPO}/{build.BRANCH}?urlpath=lab/tree/{rel.as_posix()}"
    assert binder in links


def test_the_screenshots_are_taken(crawl):
    for name in ("05_training_update_rule.png", "06_evaluation_gif.png"):
        assert (ARTIFACTS / name).stat().st_size > 10_000


def test_links_to_pages_stay_images_are_copied_and_other_files_go_to_github(tmp_path):
    rel = Path("notebooks/05_training.ipynb")
    staged = {rel, Path("exercises/05_training.ipynb")}
    markdown = ("[exercise](../exercises/05_training.ipynb#4b) [solution](../solutions/05_training.ipynb) "
                "![shot](../docs/screenshots/explorer_after_slider.png) [web](https://example.org/a.py) "
                "[here](#recap) [gone](../nowhere.ipynb)")
    out = build_site.relink(markdown, rel, staged, tmp_path)
    github = f"https://github.com/{build.REPO}/blob/{build.BRANCH}"
    assert out == ("[exercise](../exercises/05_training.ipynb#4b) "
                   f"[solution]({github}/solutions/05_training.ipynb) "
                   "![shot](../docs/screenshots/explorer_after_slider.png) [web](https://example.org/a.py) "
                   "[here](#recap) [gone](../nowhere.ipynb)")
    copied = tmp_path / "docs" / "screenshots" / "explorer_after_slider.png"
    assert copied.read_bytes() == (ROOT / "docs" / "screenshots" / "explorer_after_slider.png").read_bytes()
