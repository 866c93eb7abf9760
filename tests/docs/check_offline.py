#!/usr/bin/env python3
"""The built HTML docs work offline (docs/build_html.sh):

    python3 tests/docs/check_offline.py OUTDIR      check the built pages
    python3 tests/docs/check_offline.py --self-test  show that a CDN script and a missing file are caught

* every script, style sheet, image, font or frame a page or style sheet loads is a relative path
  to a file that exists in OUTDIR (links a reader may follow, <a href="https://...">, are fine);
* no file in OUTDIR (pages, styles, the MathJax copy) names a CDN host.
"""
import os
import re
import sys
import tempfile

RESOURCE = re.compile(r"<(script|img|link|iframe|source|video|audio|embed|object)\b[^>]*?"
                      r"\b(src|href|data)\s*=\s*[\"']([^\"']+)[\"']", re.I)
CSS_URL = re.compile(r"url\(\s*[\"']?([^\"')]+)[\"']?\s*\)", re.I)
CDN = re.compile(r"(cdn\.mathjax\.org|cdnjs|jsdelivr|unpkg\.com|googleapis\.com|gstatic\.com|polyfill\.io|"
                 r"bootstrapcdn|https?://[^\s\"'/]*cdn[^\s\"'/]*)", re.I)


def check(out):
    problems, pages = [], 0
    for base, _, names in os.walk(out):
        for name in names:
            path = os.path.join(base, name)
            rel = os.path.relpath(path, out)
            try:
                text = open(path, encoding="utf-8").read()
            except UnicodeDecodeError:
                continue                                    # fonts, images
            for m in CDN.finditer(text):
                problems.append(f"{rel}: names a CDN: {m.group(0)}")
            refs = []
            if name.endswith(".html"):
                pages += 1
                refs = [m.group(3) for m in RESOURCE.finditer(text)]
                refs += [m.group(1) for m in CSS_URL.finditer(" ".join(re.findall(r"<style[^>]*>(.*?)</style>", text, re.S)))]
            elif name.endswith(".css"):
                refs = CSS_URL.findall(text)
            for ref in refs:
                if re.match(r"^([a-z][a-z0-9+.-]*:|//)", ref, re.I) and not ref.startswith("data:"):
                    problems.append(f"{rel}: loads {ref} from outside")
                elif not ref.startswith("data:"):
                    target = os.path.normpath(os.path.join(base, ref.split("?")[0].split("#")[0]))
                    if not os.path.exists(target):
                        problems.append(f"{rel}: loads {ref}, which is not in {out}")
    if pages == 0:
        problems.append(f"{out}: no HTML page (run sh docs/build_html.sh {out})")
    return pages, problems


def self_test():
    with tempfile.TemporaryDirectory() as out:
        with open(os.path.join(out, "a.html"), "w") as f:
            f.write('<script src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml.js"></script>'
                    '<img src="images/missing.png"><a href="https://example.org/paper.pdf">fine</a>')
        _, problems = check(out)
    caught = [p for p in problems if "names a CDN" in p] and [p for p in problems if "loads https:" in p] \
        and [p for p in problems if "missing.png" in p] and not [p for p in problems if "example.org" in p]
    print("self-test:", "a CDN script and a missing image are caught" if caught else f"FAILED: {problems}")
    return 0 if caught else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    pages, problems = check(sys.argv[1])
    for p in problems:
        print("FAIL:", p)
    print(f"offline check: {pages} pages,", f"{len(problems)} problem(s)" if problems else "everything they load is local")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
