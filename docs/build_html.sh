#!/bin/sh
# The docs as static HTML pages that work offline (docs/index.md):
#   sh docs/build_html.sh [OUTDIR]          (default: build/docs-html)
# One page per docs/*.md (pandoc, GitHub's Markdown with $...$ math), the formulas typeset by
# Debian's MathJax copied next to the pages, the images copied, links between pages rewritten
# from .md to .html.  Needs the Debian packages pandoc and libjs-mathjax (scripts/setup.sh).
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-"$ROOT/build/docs-html"}
MATHJAX=${VR_MATHJAX_DIR:-/usr/share/javascript/mathjax}
DOCS="$ROOT/docs"

if ! command -v pandoc >/dev/null 2>&1; then
    echo "build_html.sh: pandoc is missing: apt-get install pandoc (scripts/setup.sh installs it)" >&2
    exit 1
fi
if [ ! -f "$MATHJAX/MathJax.js" ] || [ ! -f "$MATHJAX/config/TeX-AMS_CHTML.js" ]; then
    echo "build_html.sh: no MathJax 2 in $MATHJAX: apt-get install libjs-mathjax (scripts/setup.sh)" >&2
    exit 1
fi

mkdir -p "$OUT"
rm -rf "$OUT/mathjax" "$OUT/images" "$OUT/style.css"
rm -f "$OUT"/*.html

# ---- MathJax: just what the TeX-AMS_CHTML configuration loads (about 2 MB of 54) ---------------
copy_mathjax() {  # copy_mathjax PATH...   (paths inside the MathJax folder)
    for path in "$@"; do
        mkdir -p "$OUT/mathjax/$(dirname "$path")"
        cp -RL "$MATHJAX/$path" "$OUT/mathjax/$path"
    done
}
copy_mathjax MathJax.js config/TeX-AMS_CHTML.js extensions jax/input/TeX jax/output/CommonHTML \
             jax/output/PreviewHTML jax/element fonts/HTML-CSS/TeX/woff fonts/HTML-CSS/TeX/otf
[ -d "$DOCS/images" ] && cp -R "$DOCS/images" "$OUT/images"
cp "$DOCS/style.css" "$OUT/style.css"

# ---- the pages -----------------------------------------------------------------------------
chapters=$(cd "$DOCS" && ls [0-9][0-9]_*.md 2>/dev/null | sort || true)
index_md=$(mktemp)
trap 'rm -f "$index_md"' EXIT
python3 "$DOCS/check_docs.py" --root "$ROOT" --print-index > "$index_md"   # a fresh chapter list

pages=0
for md in "$DOCS"/*.md; do
    name=$(basename "$md" .md)
    source=$md
    [ "$name" = index ] && source=$index_md
    title=$(sed -n 's/^# //p' "$md" | head -n 1)
    set -- --metadata "pagetitle=${title:-$name}"
    case "$name" in
        [0-9][0-9]_*)
            prev=$(echo "$chapters" | grep -B1 -x "$name.md" | grep -vx "$name.md" || true)
            next=$(echo "$chapters" | grep -A1 -x "$name.md" | grep -vx "$name.md" || true)
            [ -n "$prev" ] && set -- "$@" -V "prev=${prev%.md}.html"
            [ -n "$next" ] && set -- "$@" -V "next=${next%.md}.html"
            set -- "$@" --toc --toc-depth=2 ;;
    esac
    pandoc --from gfm+tex_math_dollars --to html5 --standalone \
        --template="$DOCS/template.html" --lua-filter="$DOCS/md_links.lua" \
        --mathjax='mathjax/MathJax.js?config=TeX-AMS_CHTML' "$@" \
        --output "$OUT/$name.html" "$source"
    pages=$((pages + 1))
done
echo "build_html.sh: $pages pages in $OUT (open $OUT/index.html)"
