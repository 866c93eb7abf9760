#!/usr/bin/env python3
"""The classroom exercises' tool (exercises/README.md, docs/teachers.md).

    python3 exercises/exercise.py list [--chapter NN]
    python3 exercises/exercise.py stub --file SRC --name NAME --chapter NN --out OUT
    python3 exercises/exercise.py student --chapter NN --out DIR
    python3 exercises/exercise.py self-test --chapter NN

An exercise is a region of a source file between an opening and a closing marker comment,
    // [exercise:NAME] what to write                  (the opening line, a label for the reader)
    ...the solution...
    // [/exercise:NAME] stub: return 6;               (the closing line; "stub: CODE" is optional)
and a line  vr_add_exercise(NAME FILE path ...)  in exercises/NN_name/exercises.cmake that says how
to check it.  The student version keeps both marker lines and puts a TODO line and the stub (if
any) between them, so it compiles and runs, and the exercise's check fails on it until the
student writes the missing part.
"""
import argparse
import filecmp
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SKIP_DIRS = {".git", "build", "out", os.path.join("data", "cranium"), ".gl"}
TEACHER_ONLY = re.compile(r"^exercises/[0-9][0-9]_[^/]+/notes\.md$")   # answers: not in the student version


def marker(kind_prefix, name):
    # kind_prefix is "" for the opening marker and "/" for the closing one.
    return re.compile(r"^(\s*)(//|#)\s*\[" + kind_prefix + r"exercise:" + re.escape(name) + r"\](.*)$")


class ExerciseError(Exception):
    pass


def manifest(root, chapter=None):
    """[(chapter, chapter_dir, name, file)] from exercises/NN_name/exercises.cmake, in order."""
    out = []
    base = os.path.join(root, "exercises")
    for folder in sorted(os.listdir(base)):
        path = os.path.join(base, folder, "exercises.cmake")
        if not re.match(r"^[0-9][0-9]_", folder) or not os.path.isfile(path):
            continue
        if chapter is not None and folder[:2] != chapter:
            continue
        text = re.sub(r"#[^\n]*", "", open(path, encoding="utf-8").read())
        for call in re.finditer(r"vr_add_exercise\(\s*([A-Za-z0-9_]+)(.*?)\)", text, re.S):
            file_match = re.search(r"\bFILE\s+(\S+)", call.group(2))
            if not file_match:
                raise ExerciseError(f"{path}: vr_add_exercise({call.group(1)} ...) has no FILE")
            out.append((folder[:2], folder, call.group(1), file_match.group(1)))
    return out


def stub_lines(lines, name, chapter, where):
    """LINES with exercise NAME's region replaced by the student's TODO and stub."""
    opening, closing = marker("", name), marker("/", name)
    starts = [i for i, l in enumerate(lines) if opening.match(l)]
    ends = [i for i, l in enumerate(lines) if closing.match(l)]
    if len(starts) != 1 or len(ends) != 1 or ends[0] < starts[0]:
        raise ExerciseError(f"{where}: needs exactly one [exercise:{name}] ... [/exercise:{name}] pair "
                            f"(found {len(starts)} opening, {len(ends)} closing)")
    start, end = starts[0], ends[0]
    indent, leader = opening.match(lines[start]).group(1), opening.match(lines[start]).group(2)
    tail = closing.match(lines[end]).group(3)
    stub = tail.split("stub:", 1)[1].strip() if "stub:" in tail else ""
    body = [f"{indent}{leader} TODO(student): write this part, then run: sh exercises/check.sh {chapter} {name}"]
    if stub:
        body.append(indent + stub)
    return lines[:start + 1] + body + lines[end:]


def stub_file(source, name, chapter, out):
    with open(source, encoding="utf-8") as f:
        lines = f.read().split("\n")
    result = "\n".join(stub_lines(lines, name, chapter, source))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w", encoding="utf-8") as f:
        f.write(result)


def tree_files(root):
    """The repository's files: git's list (tracked and not ignored) where there is one."""
    try:
        listing = subprocess.run(["git", "-C", root, "ls-files", "-co", "--exclude-standard", "-z"],
                                 check=True, capture_output=True).stdout.decode()
        return sorted(f for f in listing.split("\0") if f and os.path.isfile(os.path.join(root, f)))
    except (OSError, subprocess.CalledProcessError):
        files = []
        for base, dirs, names in os.walk(root):
            rel_base = os.path.relpath(base, root)
            dirs[:] = [d for d in dirs if os.path.normpath(os.path.join(rel_base, d)) not in SKIP_DIRS]
            files += [os.path.normpath(os.path.join(rel_base, n)) for n in names]
        return sorted(files)


def make_student_tree(root, chapter, out):
    exercises = manifest(root, chapter)
    if not exercises:
        raise ExerciseError(f"chapter {chapter} has no exercises (exercises/{chapter}_*/exercises.cmake)")
    if os.path.exists(out) and os.listdir(out):
        raise ExerciseError(f"{out}: exists and is not empty; give a new folder")
    for rel in tree_files(root):
        if TEACHER_ONLY.match(rel):
            continue
        target = os.path.join(out, rel)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy2(os.path.join(root, rel), target)
    for _, _, name, rel in exercises:
        stub_file(os.path.join(out, rel), name, chapter, os.path.join(out, rel))
    # The pages quote exercise regions: refresh them so they show the stub, not the solution.
    # (Problems the pages have in the original tree stay; docs.check reports them there.)
    subprocess.run([sys.executable, os.path.join(out, "docs", "check_docs.py"), "--root", out, "--fix"],
                   stdout=subprocess.DEVNULL)
    return exercises


def self_test(root, chapter):
    """The student tree for CHAPTER: stubs in place, the rest unchanged, no solution in the pages."""
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "student")
        exercises = make_student_tree(root, chapter, out)
        changed = sorted({rel for _, _, _, rel in exercises})
        for rel in changed:
            expected = open(os.path.join(root, rel), encoding="utf-8").read().split("\n")
            names = [name for _, _, name, r in exercises if r == rel]
            for name in names:
                expected = stub_lines(expected, name, chapter, rel)
            student = open(os.path.join(out, rel), encoding="utf-8").read().split("\n")
            if student != expected:
                failures.append(f"{rel}: the student version is not the original with {names} stubbed")
            again = student
            for name in names:
                again = stub_lines(again, name, chapter, rel)
            if again != student:
                failures.append(f"{rel}: stubbing the student version again changes it")
        # The pages a student reads up to this chapter must not give the answer away.  Later
        # chapters may translate the same code (chapter 07's GLSL slab test mirrors chapter 01).
        pages = [os.path.join(out, "docs", p) for p in sorted(os.listdir(os.path.join(out, "docs")))
                 if p.endswith(".md") and not (p[:2].isdigit() and int(p[:2]) > int(chapter))]
        for _, _, name, rel in exercises:
            original = open(os.path.join(root, rel), encoding="utf-8").read().split("\n")
            start = next(i for i, l in enumerate(original) if marker("", name).match(l))
            end = next(i for i, l in enumerate(original) if marker("/", name).match(l))
            solution = [l.strip() for l in original[start + 1:end] if len(l.strip()) > 20]
            for page in pages:
                text = open(page, encoding="utf-8").read()
                leaked = [l for l in solution if l in text]
                if leaked:
                    failures.append(f"{os.path.relpath(page, out)} of the student version still shows "
                                    f"the solution of {name}: {leaked[0]}")
        for rel in tree_files(root):
            if TEACHER_ONLY.match(rel):
                if os.path.exists(os.path.join(out, rel)):
                    failures.append(f"{rel}: the teacher's notes are in the student version")
            elif not os.path.isfile(os.path.join(out, rel)):
                failures.append(f"{rel}: missing from the student version")
            elif rel not in changed and not rel.startswith("docs/") and \
                    not filecmp.cmp(os.path.join(root, rel), os.path.join(out, rel), shallow=False):
                failures.append(f"{rel}: changed in the student version")
        checks = [subprocess.run([sys.executable, os.path.join(tree, "docs", "check_docs.py"), "--root", tree],
                                 capture_output=True, text=True) for tree in (root, out)]
        if checks[1].returncode != 0 and checks[0].returncode == 0:
            failures.append("the docs check passes here but fails in the student version:\n" + checks[1].stdout)
    for f in failures:
        print("FAILED:", f)
    print(f"student version of chapter {chapter}: {len(exercises)} exercises,",
          "FAILED" if failures else "stubs in place, nothing else changed, no solution in the pages")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("list", help="list the exercises")
    p.add_argument("--chapter")
    p = sub.add_parser("stub", help="write the student's version of one file")
    p.add_argument("--file", required=True)
    p.add_argument("--name", required=True)
    p.add_argument("--chapter", required=True)
    p.add_argument("--out", required=True)
    p = sub.add_parser("student", help="copy the repository with a chapter's exercises stubbed")
    p.add_argument("--chapter", required=True)
    p.add_argument("--out", required=True)
    p = sub.add_parser("self-test", help="check the student version of a chapter")
    p.add_argument("--chapter", required=True)
    args = parser.parse_args()
    try:
        if args.command == "list":
            for chapter, folder, name, rel in manifest(ROOT, args.chapter):
                print(f"{chapter} {name:16} {rel:40} sh exercises/check.sh {chapter} {name}")
        elif args.command == "stub":
            stub_file(args.file, args.name, args.chapter, args.out)
        elif args.command == "student":
            exercises = make_student_tree(ROOT, args.chapter, args.out)
            print(f"student version of chapter {args.chapter} in {args.out}:")
            for chapter, _, name, rel in exercises:
                print(f"  {name:16} in {rel:40} check: sh exercises/check.sh {chapter} {name}")
        else:
            return self_test(ROOT, args.chapter)
    except ExerciseError as e:
        print(f"exercise.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
