"""Opens granbeam galleries (index.html) in headless Chromium and checks that every image loaded
and every link resolves (ctest label "browser"; make check-gallery for a profile's own gallery).

    python3 tests/browser/check_gallery.py [--chromium PATH] INDEX.html|FOLDER ...

A FOLDER stands for every <folder>/*/index.html and <folder>/*/*/index.html (docs/gallery: each
published gallery and the pages inside one, such as a profile's archive/ page). For each
gallery, a copy of its index.html with a checking script appended is written next to it (so that
relative addresses resolve as in the original; removed afterwards) and loaded by Chromium from
file:// with --dump-dom. After the page's load event the script records every <img> (complete,
naturalWidth, naturalHeight) and fetches every local <a href> by XMLHttpRequest (status, byte
length, first bytes), then writes the record into the page as JSON. This script then checks that
Chromium saw the <img> and <a> elements the HTML holds, that every image decoded at the size its
PNG header states, and that every link target was read in full (its size on disk) with the
signature of its type (%PDF for .pdf; text for .md and .tex). Links with a scheme (http:, ...) are
not fetched (no network) and are listed. Exits 77 (skipped) when there is no Chromium.
"""
import argparse
import glob
import html
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import urllib.parse

sys.dont_write_bytecode = True  # the helper below lives in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from png_file import png_chunks  # noqa: E402

RESULT_ID = "granbeam-gallery-check"
CHECKER = """
<script>
(function () {
  function report(r) {
    var p = document.createElement("pre");
    p.id = "%(id)s";
    p.textContent = JSON.stringify(r);
    document.body.appendChild(p);
  }
  window.addEventListener("load", function () {
    var r = {images: [], links: []}, pending = 1;
    function done() { if (--pending === 0) report(r); }
    Array.prototype.forEach.call(document.images, function (img) {
      r.images.push({src: img.getAttribute("src"), complete: img.complete,
                     width: img.naturalWidth, height: img.naturalHeight});
    });
    Array.prototype.forEach.call(document.querySelectorAll("a[href]"), function (a) {
      var href = a.getAttribute("href"), entry = {href: href};
      r.links.push(entry);
      if (/^[a-z][a-z0-9+.-]*:/i.test(href) || href.charAt(0) === "#") {
        entry.skipped = true;
        return;
      }
      pending++;
      var x = new XMLHttpRequest();
      x.open("GET", href);
      x.responseType = "arraybuffer";
      x.onload = function () {
        var bytes = new Uint8Array(x.response || new ArrayBuffer(0));
        entry.status = x.status;
        entry.bytes = bytes.length;
        entry.head = Array.prototype.slice.call(bytes, 0, 16);
        entry.text = Array.prototype.every.call(bytes.slice(0, 4096), function (b) {
          return b === 9 || b === 10 || b === 13 || b >= 32;
        });
        done();
      };
      x.onerror = function () { entry.error = "XMLHttpRequest failed"; done(); };
      x.send();
    });
    done();
  });
})();
</script>
""" % {"id": RESULT_ID}
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


class Elements(html.parser.HTMLParser):
    """The src of every <img> and the href of every <a> of a page, in document order."""

    def __init__(self):
        super().__init__()
        self.images, self.links = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img" and "src" in a:
            self.images.append(a["src"])
        if tag == "a" and "href" in a:
            self.links.append(a["href"])


def local_path(folder, ref):
    return os.path.normpath(os.path.join(folder, urllib.parse.unquote(ref.split("#")[0])))


def run_chromium(chromium, page, profile):
    # --no-sandbox: CI runs as root; a fresh profile folder keeps ~/.config untouched; virtual time
    # lets the load event and the requests finish before the DOM is dumped.
    cmd = [chromium, "--headless", "--disable-gpu", "--no-sandbox",
           "--allow-file-access-from-files", f"--user-data-dir={profile}",
           "--virtual-time-budget=10000", "--dump-dom", "file://" + urllib.parse.quote(page)]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    except subprocess.TimeoutExpired:
        return None, "chromium did not finish within 180 s"
    if r.returncode != 0:
        return None, f"chromium exited {r.returncode}: {r.stderr.strip()[-500:]}"
    m = re.search(r'<pre id="%s">(.*?)</pre>' % RESULT_ID, r.stdout, re.S)
    if not m:
        return None, "no result in the dumped page (the check did not finish)"
    return json.loads(html.unescape(m.group(1))), None


def check_gallery(chromium, index):
    folder = os.path.dirname(index)
    with open(index, encoding="utf-8") as f:
        source = f.read()
    parsed = Elements()
    parsed.feed(source)
    check(parsed.images, f"{index}: no <img> in the page")
    page = os.path.join(folder, f".index.check.{os.getpid()}.html")
    at = source.rfind("</body>")
    probe = source[:at] + CHECKER + source[at:] if at >= 0 else source + CHECKER
    profile = tempfile.mkdtemp(prefix="granbeam-chromium-")
    try:
        with open(page, "w", encoding="utf-8") as f:
            f.write(probe)
        result, error = run_chromium(chromium, page, profile)
    finally:
        if os.path.exists(page):
            os.remove(page)
        shutil.rmtree(profile, ignore_errors=True)
    check(error is None, f"{index}: {error}")
    if result is None:
        return
    got_images = [i["src"] for i in result["images"]]
    got_links = [a["href"] for a in result["links"]]
    check(got_images == parsed.images, f"{index}: Chromium saw images {got_images}, the HTML has "
          f"{parsed.images}")
    check(got_links == parsed.links, f"{index}: Chromium saw links {got_links}, the HTML has "
          f"{parsed.links}")
    n_failed = len(failures)
    for img in result["images"]:
        path = local_path(folder, img["src"])
        ok = img["complete"] and img["width"] > 0
        check(ok, f"{index}: <img src={img['src']}> did not load (complete {img['complete']}, "
              f"naturalWidth {img['width']})")
        if ok and path.endswith(".png"):
            # A truncated PNG still reports its header's size: check the whole file too.
            info = png_chunks(path)
            check(not isinstance(info, str), f"{index}: {img['src']}: {info}")
            if not isinstance(info, str):
                check((img["width"], img["height"]) == info[:2],
                      f"{index}: {img['src']} decoded at {img['width']} x {img['height']}, its "
                      f"PNG header says {info[0]} x {info[1]}")
    images_failed = len(failures) - n_failed
    skipped = []
    for a in result["links"]:
        href = a["href"]
        if a.get("skipped"):
            skipped.append(href)
            continue
        path = local_path(folder, href)
        if "error" in a:
            check(False, f"{index}: <a href={href}>: {a['error']} ({path} missing or unreadable)")
            continue
        on_disk = os.path.getsize(path) if os.path.isfile(path) else None
        check(a["status"] in (0, 200) and a["bytes"] > 0 and a["bytes"] == on_disk,
              f"{index}: <a href={href}>: status {a['status']}, {a['bytes']} bytes read, "
              f"{on_disk} on disk")
        head = bytes(a["head"])
        if href.endswith(".pdf"):
            check(head.startswith(b"%PDF-"),
                  f"{index}: {href} does not start with %PDF- ({head!r})")
        if href.endswith((".md", ".tex", ".txt", ".dat")):
            check(a["text"], f"{index}: {href} is not text")
    links_failed = len(failures) - n_failed - images_failed
    local = len(result["links"]) - len(skipped)
    print(f"{index}: {len(result['images'])} images, {images_failed} failed; {local} local links, "
          f"{links_failed} failed" + (f"; not fetched: {' '.join(skipped)}" if skipped else ""))


def galleries(paths):
    out = []
    for p in paths:
        if os.path.isdir(p):
            # Each gallery, and the pages inside one (<p>/<profile>/archive/index.html).
            found = sorted(q for pattern in ("*/index.html", "*/*/index.html")
                           for q in glob.glob(os.path.join(glob.escape(p), pattern)))
            if not found:
                sys.exit(f"check_gallery: {p}: no */index.html")
            out += found
        elif os.path.isfile(p):
            out.append(p)
        else:
            sys.exit(f"check_gallery: {p}: no such file or folder")
    return [os.path.abspath(p) for p in out]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--chromium", default="chromium",
                    help="Chromium executable (default: chromium)")
    ap.add_argument("paths", nargs="+", metavar="INDEX.html|FOLDER")
    a = ap.parse_args()
    chromium = shutil.which(a.chromium)
    if chromium is None:
        print(f"BrowserGallery skipped: no Chromium '{a.chromium}' "
              "(make deps-viz installs chromium)")
        sys.exit(77)
    for index in galleries(a.paths):
        check_gallery(chromium, index)
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")
    print("every image loaded and every link resolved")


if __name__ == "__main__":
    main()
