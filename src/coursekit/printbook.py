"""The whole course as one printable PDF (``make pdf``, ``python -m coursekit.printbook``).

The built HTML book (``_build/html``, from ``make book``) is printed page by page, in the
order of ``_toc.yml``, by headless Chromium (Debian's ``chromium``, driven by Playwright as
the browser tests drive it), then the pages are joined behind a printed contents page with
``pdfunite`` (Debian's ``poppler-utils``, whose ``pdfinfo`` also counts the pages).

Every page is served from a loopback HTTP server (the explorer is an ES module, which
Chromium does not import from ``file://``) and printed only once it has finished: MathJax
has typeset every formula, every image has loaded, every root-locus explorer has drawn its
starting design. Then the page is frozen for paper: each explorer's two canvases become
still images of what they draw, and a line under it gives its starting numbers (the values
of its embedded JSON state; the explorer's own title line above names the plant); the
firmware twin's animation keeps its first frame and gets the same kind of line. An audit
table's published formula, which the HTML shows as its TeX source, is typeset by MathJax. The print stylesheet
(``print_templates/print.css``) hides the site's navigation, the hidden code cells'
toggles and every explorer control. The audit tables' dropdowns are opened.

The page numbers run through the whole PDF (each page is printed with its page counter
starting after the pages before it), and the contents page lists each part, each chapter
and the page it starts on. No network access is needed: the book is offline already.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import html
import http.server
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

__all__ = ["DEFAULT_OUTPUT", "PRINT_CSS", "Chapter", "PrintResult", "book_title", "chapters",
           "print_book", "main"]

DEFAULT_OUTPUT = Path("_build") / "pdf" / "coursekit.pdf"
PRINT_CSS = Path(__file__).with_name("print_templates") / "print.css"
CHROMIUM_PATH = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"]
#: The browser's window while a page renders: the width of the printed column (A4 less the
#: margins of print.css, at 96 px per inch), so that the explorers draw at the printed size.
VIEWPORT = {"width": 690, "height": 1000}
#: How long one page may take to load and render (a busy machine is slow, never stuck).
PAGE_TIMEOUT_MS = 120_000


@dataclass(frozen=True)
class Chapter:
    """One page of the book in the PDF: ``docname`` as in ``_toc.yml``, its ``title`` (the
    page's heading), the ``part`` caption it sits under (``None`` for the root page), and
    once printed, its ``first_page`` in the whole PDF and its number of ``pages``."""

    docname: str
    title: str
    part: str | None
    first_page: int = 0
    pages: int = 0

    @property
    def html_path(self) -> str:
        return f"{self.docname}.html"


@dataclass(frozen=True)
class PrintResult:
    path: Path
    pages: int
    size_bytes: int
    seconds: float
    contents_pages: int
    chapters: tuple[Chapter, ...]


# ------------------------------------------------------------------ the book's pages

def _toc_entries(root: Path) -> list[tuple[str, str | None]]:
    import yaml

    toc = yaml.safe_load((root / "_toc.yml").read_text(encoding="utf-8"))
    entries: list[tuple[str, str | None]] = [(str(toc["root"]), None)]

    def walk(items: Sequence[dict[str, Any]], part: str | None) -> None:
        for item in items:
            if "file" in item:
                entries.append((str(item["file"]), part))
            walk(item.get("sections", []), part)

    for part in toc.get("parts", []):
        walk(part.get("chapters", []), str(part.get("caption", "")) or None)
    walk(toc.get("chapters", []), None)
    return entries


_TITLE = re.compile(r"<title>(.*?)</title>", re.S)
_H1 = re.compile(r"<h1[^>]*>(.*?)</h1>", re.S)


def _text(fragment: str) -> str:
    fragment = re.sub(r'<a class="headerlink".*?</a>', "", fragment, flags=re.S)
    return " ".join(html.unescape(re.sub(r"<[^>]+>", "", fragment)).split())


def page_title(page: Path) -> str:
    """The heading of a built page (its first ``<h1>``, else its ``<title>``)."""
    text = page.read_text(encoding="utf-8")
    match = _H1.search(text) or _TITLE.search(text)
    if not match:
        raise ValueError(f"page: {page} has no <h1> and no <title>")
    return _text(match.group(1)).split(" \u2014 ")[0]


def book_title(root: Path) -> str:
    import yaml

    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8")) or {}
    return str(config.get("title", "The course"))


def chapters(root: Path, html_dir: Path) -> list[Chapter]:
    """The pages of ``_toc.yml``, in order, with their titles from the built book."""
    out = []
    for docname, part in _toc_entries(root):
        page = html_dir / f"{docname}.html"
        if not page.is_file():
            raise ValueError(f"html_dir: {html_dir} has no {docname}.html (build the book: make book)")
        out.append(Chapter(docname, page_title(page), part))
    return out


# ------------------------------------------------------------------ tools

def _tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise RuntimeError(f"{name} not found: install Debian's poppler-utils (apt-get install poppler-utils)")
    return path


def pdf_pages(path: Path) -> int:
    """The number of pages of the PDF ``path`` (``pdfinfo``)."""
    out = subprocess.run([_tool("pdfinfo"), str(path)], check=True, capture_output=True, text=True).stdout
    match = re.search(r"^Pages:\s+(\d+)", out, re.M)
    if not match:
        raise RuntimeError(f"pdfinfo gave no page count for {path}")
    return int(match.group(1))


def _chromium() -> str:
    path = CHROMIUM_PATH if Path(CHROMIUM_PATH).is_file() else shutil.which("chromium")
    if path is None:
        raise RuntimeError("Chromium not found: install Debian's chromium (apt-get install chromium)")
    return path


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - the stdlib's name
        pass


@contextlib.contextmanager
def _serve(directory: Path) -> Iterator[str]:
    handler = functools.partial(_QuietHandler, directory=str(directory))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


# ------------------------------------------------------------------ one page

#: Resolves when the page has finished: fonts, images, MathJax, the explorers' first drawing.
_READY = """async () => {
  for (const img of document.images) img.loading = "eager";
  await document.fonts.ready;
  await Promise.all([...document.images].map((img) => img.complete ? null :
    new Promise((ok) => { img.addEventListener("load", ok); img.addEventListener("error", ok); })));
  if (document.querySelector('script[src*="mathjax"]')) {
    while (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) {
      await new Promise((ok) => setTimeout(ok, 50));
    }
    await MathJax.startup.promise;
  }
  return true;
}"""

_EXPLORERS_DRAWN = """() => [...document.querySelectorAll("div.ck-explorer")].every(
  (el) => el.coursekitExplorer && el.coursekitExplorer.result())
  && [...document.querySelectorAll("div.ck-studio")].every((el) => el.coursekitStudio && el.coursekitStudio.result())
  && [...document.querySelectorAll("div.ck-twin")].every((el) => el.coursekitTwin && el.coursekitTwin.result())"""

#: Freezes the page for paper (see the module docstring); returns what it did.
_FREEZE = r"""async () => {
  const num = (v) => typeof v === "number" ? String(+v.toPrecision(6)) : String(v);
  const line = (text) => { const p = document.createElement("p"); p.className = "ck-print-start"; p.textContent = text; return p; };
  let explorers = 0, twins = 0;
  for (const el of document.querySelectorAll("div.ck-explorer")) {
    const state = JSON.parse(el.querySelector('script[type="application/json"]').textContent);
    for (const canvas of el.querySelectorAll("canvas")) {
      const img = document.createElement("img");
      img.className = "ckx-still " + canvas.className;
      img.src = canvas.toDataURL("image/png");
      img.alt = canvas.getAttribute("aria-label") || "";
      canvas.replaceWith(img);
    }
    el.append(line(`Printed at its starting design (the plant above): ` +
      `PD zero z_PD = ${num(state.pd_zero)}, PI zero z_PI = ${num(state.pi_zero)}, gain K = ${num(state.gain)}, ` +
      `sample time T = ${num(state.sample_time * 1000)} ms; requirements: overshoot at most ${num(state.overshoot_pct)} %, ` +
      `settling time (2 %) at most ${num(state.settling_time)} s. In the HTML book, drag a zero or a pole to move it.`));
    explorers += 1;
  }
  const stills = (el, cls) => {
    for (const canvas of el.querySelectorAll("canvas")) {
      const img = document.createElement("img");
      img.className = cls + " " + canvas.className;
      img.src = canvas.toDataURL("image/png");
      img.alt = canvas.getAttribute("aria-label") || "";
      canvas.replaceWith(img);
    }
  };
  let studios = 0, twinExplorers = 0;
  for (const el of document.querySelectorAll("div.ck-studio")) {
    const s = el.coursekitStudio.state(), c = s.compensator;
    const root = ([re, im]) => im > 0 ? `${num(re)} ± j${num(im)}` : num(re);
    stills(el, "cks-still");
    el.append(line(`Printed at its starting compensator (the plant above): gain K = ${num(c.gain)}, ` +
      `zeros at s = ${c.zeros.map(root).join(", ") || "none"}, poles at s = ${c.poles.map(root).join(", ") || "none"}, ` +
      `sample time T = ${num(s.sample_time * 1000)} ms. In the HTML book, drag a zero, a pole or the Bode magnitude to move it.`));
    studios += 1;
  }
  for (const el of document.querySelectorAll("div.ck-twin")) {
    const verdict = el.querySelector(".ckt-verdict");
    stills(el, "ckt-still");
    el.append(line(`Printed as it starts: ${verdict ? verdict.textContent.trim() : ""} In the HTML book, change the law, ` +
      `its gains, the micro-step mode or the push, and the twin runs again.`));
    twinExplorers += 1;
  }
  for (const el of document.querySelectorAll("div.coursekit-twin-animation")) {
    const data = JSON.parse(document.getElementById(el.id + "-data").textContent);
    const v = (a) => (a && a[0] !== null && a[0] !== undefined) ? a[0] : 0;
    el.append(line(`Printed at its first frame: t = ${num(v(data.t))} s, wheel position x = ` +
      `${num(v(data.x))} m, tilt = ${num(v(data.tilt))} deg; ${data.t.length} frames up to ` +
      `t = ${num(data.t[data.t.length - 1])} s play in the HTML book.`));
    twins += 1;
  }
  for (const d of document.querySelectorAll("details.audit-dropdown")) d.open = true;
  // an audit table's published formula is its TeX source: typeset it (MathJax is on the page)
  const formulas = [];
  for (const table of document.querySelectorAll(".audit-table table")) {
    const column = [...table.querySelectorAll("thead th")].findIndex((th) => th.textContent.trim() === "published");
    if (column < 0) continue;
    for (const tr of table.querySelectorAll("tbody tr")) {
      const td = tr.children[column], tex = td ? td.textContent.trim() : "";
      if (td && td.children.length === 0 && /\\[A-Za-z]+|[_^]\{/.test(tex)) {
        td.textContent = "\\(" + tex + "\\)";
        formulas.push(td);
      }
    }
  }
  if (formulas.length && window.MathJax && MathJax.typesetPromise) await MathJax.typesetPromise(formulas);
  return { explorers, twins, studios, "twin explorers": twinExplorers, formulas: formulas.length };
}"""


#: After the print stylesheet: an audit table's typeset formula wider than its column is
#: shrunk a little, or, when that would take it below 75 %, moved to a row of its own under
#: its row (and shrunk to that row's width if it must); returns how many were moved.
_FIT_FORMULAS = """() => {
  let moved = 0;
  const fit = (c, avail) => {
    const w = c.getBoundingClientRect().width;
    if (w > avail) c.style.fontSize = ((parseFloat(c.style.fontSize) || 100) * avail / w).toFixed(1) + "%";
  };
  for (const c of document.querySelectorAll(".audit-table td mjx-container")) {
    const td = c.closest("td"), avail = td.clientWidth - 6, w = c.getBoundingClientRect().width;
    if (w <= avail) continue;
    if (0.75 * w <= avail) { fit(c, avail); continue; }
    const tr = td.parentElement, row = document.createElement("tr"), cell = document.createElement("td");
    const label = document.createElement("span");
    row.className = "ck-print-formula " + tr.className;
    cell.colSpan = tr.children.length;
    label.textContent = "published:";
    cell.append(label, c);
    row.append(cell);
    tr.after(row);
    td.textContent = "(the formula below)";
    fit(c, cell.clientWidth - 80);
    moved += 1;
  }
  return moved;
}"""


def _print_page(browser: Any, url: str, target: Path, *, first_page: int, running: str) -> dict[str, int]:
    page = browser.new_page(viewport=VIEWPORT)
    try:
        page.set_default_timeout(PAGE_TIMEOUT_MS)
        page.emulate_media(media="print")
        page.goto(url, wait_until="load")
        page.evaluate(_READY)
        page.wait_for_function(_EXPLORERS_DRAWN, timeout=PAGE_TIMEOUT_MS)
        done = page.evaluate(_FREEZE)
        page.add_style_tag(content=PRINT_CSS.read_text(encoding="utf-8"))
        running_css = running.replace("\\", "\\\\").replace('"', '\\"')
        page.add_style_tag(content=f'html {{ counter-reset: page {first_page - 1}; '
                                   f'--ck-print-running: "{running_css}"; }}')
        done["wide formulas"] = page.evaluate(_FIT_FORMULAS)
        page.evaluate("() => document.fonts.ready.then(() => true)")
        page.pdf(path=str(target), prefer_css_page_size=True, print_background=True)
        return done
    finally:
        page.close()


def _contents_html(title: str, entries: Sequence[Chapter], note: str) -> str:
    rows, part = [], object()
    for ch in entries:
        if ch.part != part and ch.part is not None:
            rows.append(f'<li class="part">{html.escape(ch.part)}</li>')
        part = ch.part
        rows.append(f'<li><span class="t">{html.escape(ch.title)}</span>'
                    f'<span class="p">{ch.first_page}</span></li>')
    return f"""<!doctype html><html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>
@page {{ size: A4; margin: 22mm 20mm; }}
body {{ font: 11pt/1.45 sans-serif; color: #1b1b1b; }}
h1 {{ font-size: 22pt; margin: 0 0 6mm; }}
p.note {{ color: #444; font-size: 10pt; margin: 0 0 8mm; }}
h2 {{ font-size: 14pt; margin: 0 0 3mm; }}
ol {{ list-style: none; padding: 0; margin: 0; }}
li {{ display: flex; gap: 6px; margin: 1.2mm 0; }}
li .t {{ flex: 1; }}
li .p {{ min-width: 2.5em; text-align: right; }}
li.part {{ font-weight: 700; margin-top: 4mm; }}
</style></head><body>
<h1>{html.escape(title)}</h1>
<p class="note">{html.escape(note)}</p>
<h2>Contents</h2>
<ol>{''.join(rows)}</ol>
</body></html>"""


def print_book(root: Path, html_dir: Path | None = None, output: Path | None = None, *,
               browser: Any = None, log: Any = None) -> PrintResult:
    """Print the built book of ``root`` (``html_dir``, default ``root/_build/html``) to one
    PDF at ``output`` (default ``root/_build/pdf/coursekit.pdf``) and return what it holds.

    ``browser``: a Playwright Chromium browser to print with (the tests' session browser);
    without one, the system's Chromium is launched for the job. ``log``: called with a
    line per printed page."""
    start = time.perf_counter()
    root = Path(root).resolve()
    html_dir = Path(html_dir).resolve() if html_dir is not None else root / "_build" / "html"
    output = Path(output).resolve() if output is not None else root / DEFAULT_OUTPUT
    if not (html_dir / "index.html").is_file():
        raise ValueError(f"html_dir: no built book at {html_dir} (run: make book)")
    if output.suffix.lower() != ".pdf":
        raise ValueError(f"output: {output} does not end in .pdf")
    entries = chapters(root, html_dir)
    pdfunite = _tool("pdfunite")
    output.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="coursekit-pdf-") as tmp, _serve(html_dir) as base:
        work = Path(tmp)
        if browser is not None:
            printed, contents_pages = _print_all(browser, base, entries, book_title(root), work, log)
        else:
            from playwright.sync_api import sync_playwright

            with sync_playwright() as pw:
                own = pw.chromium.launch(executable_path=_chromium(), headless=True, args=CHROMIUM_ARGS)
                try:
                    printed, contents_pages = _print_all(own, base, entries, book_title(root), work, log)
                finally:
                    own.close()
        parts = [str(work / "contents.pdf")] + [str(work / f"{i:02d}.pdf") for i in range(len(entries))]
        joined = work / "book.pdf"
        subprocess.run([pdfunite, *parts, str(joined)], check=True, capture_output=True)
        shutil.move(str(joined), output)
    return PrintResult(output, pdf_pages(output), output.stat().st_size, time.perf_counter() - start,
                       contents_pages, tuple(printed))


_NOTE = ("The printed edition of the course's HTML book, one page of the book after the other. "
         "Each explorer is printed as what it draws at its starting state, with its starting "
         "numbers beneath it; in the HTML book the same explorers move.")


def _print_all(browser: Any, base: str, entries: Sequence[Chapter], title: str, work: Path,
               log: Any) -> tuple[list[Chapter], int]:
    """Print every page into ``work`` (``00.pdf``...) and the contents page (``contents.pdf``),
    whose length sets where the page numbers start: printed again if it is not one page."""
    say = log or (lambda _msg: None)
    contents_pages = 1
    for _attempt in range(3):
        printed, page_no = [], contents_pages + 1
        for i, ch in enumerate(entries):
            target = work / f"{i:02d}.pdf"
            done = _print_page(browser, base + ch.html_path, target, first_page=page_no,
                               running=ch.title)
            n = pdf_pages(target)
            printed.append(replace(ch, first_page=page_no, pages=n))
            extra = ", ".join(f"{v} {k}" for k, v in done.items() if v)
            say(f"printed {ch.docname}: {n} pages from page {page_no}" + (f" ({extra})" if extra else ""))
            page_no += n
        contents = browser.new_page()
        try:
            contents.set_content(_contents_html(title, printed, _NOTE))
            contents.pdf(path=str(work / "contents.pdf"), prefer_css_page_size=True)
        finally:
            contents.close()
        n = pdf_pages(work / "contents.pdf")
        if n == contents_pages:
            return printed, contents_pages
        contents_pages = n
    raise RuntimeError("the contents page's length did not settle")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m coursekit.printbook", description=__doc__.splitlines()[0])
    p.add_argument("--root", type=Path, default=Path.cwd(), help="the book's root (where _toc.yml is)")
    p.add_argument("--html", type=Path, default=None, help="the built book (default ROOT/_build/html)")
    p.add_argument("--output", type=Path, default=None, help=f"the PDF to write (default ROOT/{DEFAULT_OUTPUT})")
    p.add_argument("--quiet", action="store_true", help="print only the result")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        result = print_book(args.root, args.html, args.output,
                            log=None if args.quiet else (lambda m: print(m, flush=True)))
    except (ValueError, RuntimeError) as exc:
        print(f"coursekit.printbook: {exc}", file=sys.stderr)
        return 1
    print(f"coursekit.printbook: {result.pages} pages, {result.size_bytes / 1e6:.1f} MB, "
          f"in {result.seconds:.1f} s")
    print(f"The PDF is written: {result.path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
