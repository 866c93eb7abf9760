#!/usr/bin/env python3
"""Keep the docs honest: code quotes, the chapter index, relative links (docs/index.md, "For authors").

    python3 docs/check_docs.py            check; exit 1 with one line per problem
    python3 docs/check_docs.py --fix      refresh every quoted copy and the chapter index, then check
    python3 docs/check_docs.py --print-index   docs/index.md with a fresh chapter list (for build_html.sh)
    python3 docs/check_docs.py --self-test     show that each kind of problem is caught (a ctest)

1. Quotes.  A source file marks a region with two comment lines, a section label for the reader:
       // [quote:NAME] what this part does            (or  # [quote:NAME] ...  in CMake and shell)
       ...
       // [/quote:NAME]
   An exercise region (exercises/README.md) can be quoted the same way by its name.  A page quotes
   it with an HTML comment followed directly by a fenced block holding the copy:
       <!-- quote: common/ray_box.h slab_update -->
       ```cpp
       ...the lines between the markers, dedented, marker lines left out...
       ```
   The check fails when a quoted file or marker is missing, when a copy drifts from its source,
   and when a [quote:NAME] marker is quoted by no page (markers are few and all meaningful).
2. The index.  docs/index.md lists every docs/NN_*.md page by its first heading, between the
   lines  <!-- chapters:begin ... -->  and  <!-- chapters:end -->, and the other pages of docs/
   between  <!-- pages:begin ... -->  and  <!-- pages:end -->  (where it has those lines).
3. Links.  Every relative link and image in README.md and docs/**/*.md names a file that exists.
"""
import argparse
import difflib
import os
import re
import sys
import tempfile

SOURCE_DIRS = ["common", "chapters", "shaders", "tests", "exercises", "bench", "fuzz", "scripts"]
SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cc", ".glsl", ".vert", ".frag", ".comp", ".cmake",
                   "CMakeLists.txt", ".sh")
# A marker is a comment line of its own: the comment leader, then [quote:NAME] or [/quote:NAME]
# (or exercise), then an optional label.
MARKER = re.compile(r"^\s*(//|#)\s*\[(/?)(quote|exercise):([A-Za-z0-9_.-]+)\](.*)$")
DIRECTIVE = re.compile(r"^<!--\s*quote:\s*(\S+)\s+([A-Za-z0-9_.-]+)\s*-->\s*$")
FENCE = re.compile(r"^(```+|~~~+)\s*([\w+-]*)\s*$")
CHAPTER_PAGE = re.compile(r"^[0-9][0-9]_.*\.md$")
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
LANGUAGE = {".h": "cpp", ".hpp": "cpp", ".cpp": "cpp", ".cc": "cpp", ".glsl": "glsl", ".vert": "glsl",
            ".frag": "glsl", ".comp": "glsl", ".cmake": "cmake", ".txt": "cmake", ".sh": "sh",
            ".py": "python"}


class Problems:
    def __init__(self):
        self.lines = []

    def add(self, where, message):
        self.lines.append(f"{where}: {message}")


def read_lines(path):
    with open(path, encoding="utf-8") as f:
        return f.read().split("\n")


def write_lines(path, lines):
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def dedent(lines):
    indents = [len(l) - len(l.lstrip()) for l in lines if l.strip()]
    cut = min(indents) if indents else 0
    out = [l[cut:] if l.strip() else "" for l in lines]
    while out and not out[-1]:
        out.pop()
    while out and not out[0]:
        out.pop(0)
    return out


def scan_markers(path, rel, problems):
    """{(kind, name): (open_line, close_line)} for one source file; pairing problems reported."""
    regions, open_at = {}, {}
    for number, line in enumerate(read_lines(path), start=1):
        m = MARKER.match(line)
        if not m:
            continue
        closing, kind, name = m.group(2) == "/", m.group(3), m.group(4)
        key = (kind, name)
        if not closing:
            if key in open_at or key in regions:
                problems.add(f"{rel}:{number}", f"second [{kind}:{name}] marker in this file")
            open_at[key] = number
        elif key not in open_at:
            problems.add(f"{rel}:{number}", f"[/{kind}:{name}] without an opening [{kind}:{name}]")
        else:
            regions[key] = (open_at.pop(key), number)
    for (kind, name), number in open_at.items():
        problems.add(f"{rel}:{number}", f"[{kind}:{name}] is never closed by [/{kind}:{name}]")
    return regions


def region_text(root, rel, name, problems, where):
    """The quoted copy of region NAME of file REL: its lines, dedented, marker lines left out."""
    path = os.path.join(root, rel)
    if not os.path.isfile(path):
        problems.add(where, f"quoted file {rel} does not exist")
        return None
    regions = scan_markers(path, rel, Problems())
    span = regions.get(("quote", name)) or regions.get(("exercise", name))
    if span is None:
        problems.add(where, f"{rel} has no [quote:{name}] (or [exercise:{name}]) region: "
                            f"the marker was removed or renamed")
        return None
    lines = read_lines(path)[span[0]:span[1] - 1]
    return dedent([l for l in lines if not MARKER.match(l)])


def doc_files(root):
    files = [os.path.join(root, "README.md")] if os.path.isfile(os.path.join(root, "README.md")) else []
    for base, dirs, names in os.walk(os.path.join(root, "docs")):
        dirs[:] = sorted(d for d in dirs if d != "html")
        files += [os.path.join(base, n) for n in sorted(names) if n.endswith(".md")]
    return files


def source_files(root):
    for top in SOURCE_DIRS:
        for base, dirs, names in os.walk(os.path.join(root, top)):
            dirs.sort()
            for n in sorted(names):
                if n.endswith(SOURCE_SUFFIXES):
                    yield os.path.join(base, n)


def check_quotes(root, fix, problems):
    """Compare (or refresh) every quoted copy; returns {(file, name)} quoted."""
    quoted = set()
    for path in doc_files(root):
        rel_doc = os.path.relpath(path, root)
        lines, out, changed, i, in_fence = read_lines(path), [], False, 0, None
        while i < len(lines):
            line = lines[i]
            out.append(line)
            i += 1
            if in_fence is not None:            # a fenced example block: nothing in it is a quote
                if line.strip() == in_fence:
                    in_fence = None
                continue
            opener = FENCE.match(line.strip())
            if opener:
                in_fence = opener.group(1)
                continue
            m = DIRECTIVE.match(line)
            if not m:
                continue
            where = f"{rel_doc}:{i}"
            rel, name = m.group(1), m.group(2)
            quoted.add((os.path.normpath(rel), name))
            copy = region_text(root, rel, name, problems, where)
            fence = FENCE.match(lines[i]) if i < len(lines) else None
            end = None
            if fence:
                for j in range(i + 1, len(lines)):
                    if lines[j].strip() == fence.group(1):
                        end = j
                        break
            if fence is None or end is None:
                if copy is not None and fix:
                    language = LANGUAGE.get(os.path.splitext(rel)[1], "")
                    out += ["```" + language] + copy + ["```"]
                    changed = True
                else:
                    problems.add(where, "a quote comment must be followed directly by a fenced code block")
                continue
            block = lines[i + 1:end]
            if copy is not None and block != copy:
                if fix:
                    block, changed = copy, True
                else:
                    diff = list(difflib.unified_diff(copy, block, f"{rel} [{name}]", rel_doc, lineterm="", n=1))
                    problems.add(where, f"the copy of {rel} [{name}] drifted from the source "
                                        f"(python3 docs/check_docs.py --fix refreshes it):\n    "
                                        + "\n    ".join(diff[2:14]))
            out += [lines[i]] + block + [lines[end]]
            i = end + 1
        if changed:
            write_lines(path, out)
            print(f"refreshed quotes in {rel_doc}")
    return quoted


def check_unquoted_markers(root, quoted, problems):
    for path in source_files(root):
        rel = os.path.relpath(path, root)
        for (kind, name), (open_line, _) in scan_markers(path, rel, problems).items():
            if kind == "quote" and (os.path.normpath(rel), name) not in quoted:
                problems.add(f"{rel}:{open_line}", f"[quote:{name}] is quoted by no page: quote it "
                                                   f"(docs/index.md, \"For authors\") or remove the markers")


def page_title(path):
    return next((l[2:].strip() for l in read_lines(path) if l.startswith("# ")),
                os.path.basename(path)[:-3])


def generated_lists(root):
    """{block: lines}: the chapters in order, then every other page of docs/ (not index.md)."""
    docs = os.path.join(root, "docs")
    names = sorted(n for n in os.listdir(docs) if n.endswith(".md") and n != "index.md")
    return {
        "chapters": [f"* [{page_title(os.path.join(docs, n))}]({n})" for n in names if CHAPTER_PAGE.match(n)],
        "pages": [f"* [{page_title(os.path.join(docs, n))}]({n})" for n in names if not CHAPTER_PAGE.match(n)],
    }


def index_with_fresh_list(root, problems):
    path = os.path.join(root, "docs", "index.md")
    if not os.path.isfile(path):
        problems.add("docs/index.md", "missing")
        return None, None
    lines = read_lines(path)
    fresh = lines
    for block, items in generated_lists(root).items():
        begin = next((i for i, l in enumerate(fresh) if re.match(rf"^<!-- {block}:begin.*-->\s*$", l)), None)
        end = next((i for i, l in enumerate(fresh) if re.match(rf"^<!-- {block}:end\s*-->\s*$", l)), None)
        if begin is None or end is None or end < begin:
            if block == "chapters":
                problems.add("docs/index.md", f"needs the lines <!-- {block}:begin --> and <!-- {block}:end -->")
            continue
        fresh = fresh[:begin + 1] + items + fresh[end:]
    return lines, fresh


def check_index(root, fix, problems):
    lines, fresh = index_with_fresh_list(root, problems)
    if lines is None or lines == fresh:
        return
    if fix:
        write_lines(os.path.join(root, "docs", "index.md"), fresh)
        print("refreshed the chapter list in docs/index.md")
    else:
        problems.add("docs/index.md", "the list of pages is out of date with docs/*.md "
                                      "(python3 docs/check_docs.py --fix refreshes it)")


def check_links(root, problems):
    for path in doc_files(root):
        rel_doc = os.path.relpath(path, root)
        in_fence = None
        for number, line in enumerate(read_lines(path), start=1):
            fence = FENCE.match(line.strip()) if line.lstrip().startswith(("```", "~~~")) else None
            if fence and in_fence is None:
                in_fence = fence.group(1)
                continue
            if in_fence is not None:
                if line.strip() == in_fence:
                    in_fence = None
                continue
            for target in LINK.findall(re.sub(r"`[^`]*`", "", line)):
                if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target) or target.startswith("#"):
                    continue
                file_part = target.split("#")[0]
                if not os.path.exists(os.path.join(os.path.dirname(path), file_part)):
                    problems.add(f"{rel_doc}:{number}", f"link target {target} does not exist")


def run_checks(root, fix):
    problems = Problems()
    quoted = check_quotes(root, fix, problems)
    check_unquoted_markers(root, quoted, problems)
    check_index(root, fix, problems)
    check_links(root, problems)
    return quoted, problems


def self_test():
    """Each kind of problem on a small tree: the check must catch it, and --fix must repair drift."""
    failures = []

    def expect(root, want_ok, what, needle=""):
        _, problems = run_checks(root, fix=False)
        text = "\n".join(problems.lines)
        if want_ok != (not problems.lines) or (needle and needle not in text):
            failures.append(f"{what}: expected {'no problem' if want_ok else needle!r}, got: {text or 'no problem'}")

    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "common"))
        os.makedirs(os.path.join(root, "docs", "images"))
        source = ["int f(int x) {", "    // [quote:body] the body", "    return x + 1;",
                  "    // [/quote:body]", "}", ""]
        write_lines(os.path.join(root, "common", "f.h"), source)
        write_lines(os.path.join(root, "docs", "images", "a.png"), ["not really a png"])
        page = ["# 01 — First", "", "![a](images/a.png)", "", "<!-- quote: common/f.h body -->",
                "```cpp", "return x + 1;", "```", ""]
        write_lines(os.path.join(root, "docs", "01_first.md"), page)
        write_lines(os.path.join(root, "docs", "index.md"),
                    ["# Index", "<!-- chapters:begin -->", "* [01 — First](01_first.md)", "<!-- chapters:end -->", ""])
        expect(root, True, "a true quote")
        example = ["````", "<!-- quote: common/f.h nothing -->", "```cpp", "```", "````", ""]
        write_lines(os.path.join(root, "docs", "02_example.md"), ["# 02 — Example", ""] + example)
        run_checks(root, fix=True)
        if read_lines(os.path.join(root, "docs", "02_example.md"))[2:] != example:
            failures.append("a quote comment inside a fenced example was touched by --fix")
        expect(root, True, "a quote comment inside a fenced example is no quote")
        os.remove(os.path.join(root, "docs", "02_example.md"))
        run_checks(root, fix=True)

        write_lines(os.path.join(root, "common", "f.h"), [l.replace("x + 1", "x + 2") for l in source])
        expect(root, False, "a drifted copy", "drifted")
        run_checks(root, fix=True)
        expect(root, True, "--fix refreshes the copy")

        write_lines(os.path.join(root, "common", "f.h"), [l for l in source if "quote:body" not in l])
        expect(root, False, "a removed marker", "no [quote:body]")
        write_lines(os.path.join(root, "common", "f.h"), [l for l in source if "/quote:body" not in l])
        expect(root, False, "an unclosed marker", "never closed")
        write_lines(os.path.join(root, "common", "f.h"), source)
        run_checks(root, fix=True)

        write_lines(os.path.join(root, "common", "g.h"), ["// [quote:lonely] nobody quotes this", "int g;",
                                                          "// [/quote:lonely]", ""])
        expect(root, False, "an unquoted marker", "quoted by no page")
        os.remove(os.path.join(root, "common", "g.h"))

        write_lines(os.path.join(root, "docs", "02_second.md"), ["# 02 — Second", "", "[back](01_first.md)", ""])
        expect(root, False, "a page missing from the index", "out of date")
        run_checks(root, fix=True)
        expect(root, True, "--fix lists the new page")

        write_lines(os.path.join(root, "docs", "02_second.md"), ["# 02 — Second", "", "[gone](03_none.md)", ""])
        expect(root, False, "a broken link", "03_none.md does not exist")

    for f in failures:
        print("SELF-TEST FAILED:", f)
    print("self-test:", "FAILED" if failures else "all 10 cases behave")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        help="the repository's root (default: the one holding this script)")
    parser.add_argument("--fix", action="store_true", help="refresh quoted copies and the chapter list")
    parser.add_argument("--print-index", action="store_true", help="print docs/index.md with a fresh chapter list")
    parser.add_argument("--self-test", action="store_true", help="check that the checks catch what they should")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if args.print_index:
        problems = Problems()
        _, fresh = index_with_fresh_list(args.root, problems)
        if fresh is None:
            print("\n".join(problems.lines), file=sys.stderr)
            return 1
        sys.stdout.write("\n".join(fresh))
        return 0
    quoted, problems = run_checks(args.root, args.fix)
    for line in problems.lines:
        print(line)
    pages = len(doc_files(args.root))
    if problems.lines:
        print(f"docs check: {len(problems.lines)} problem(s) in {pages} pages")
        return 1
    print(f"docs check: {len(quoted)} quotes, {pages} pages, chapter list and links OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
