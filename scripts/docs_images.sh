#!/bin/sh
# Remakes the chapters' pictures in docs/images/ with the chapters' programs:
#   sh scripts/docs_images.sh
# Every picture docs/images/NN_*.png is a line of chapters/NN_name/renders.txt (the README's
# first command renders the same lines into out/, at full size); here each is rendered again at
# the size the page's copy has (256 x 256 for most), so the committed PNGs stay small.  Chapter
# 05's and 06's side-by-side pictures are put together from their renders (oiiotool --mosaic, left to right).
# The charts (bench_*.png, sweep_*.png) come from the benchmarks instead: docs/benchmarks.md and
# docs/speed_vs_accuracy.md give their commands.  Look at every changed picture before committing.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sh "$ROOT/scripts/setup.sh"
cd "$ROOT"
parts=$(mktemp -d)
trap 'rm -rf "$parts"' EXIT
width_of() { oiiotool --info "$1" | awk '{print $3}'; }
height_of() { oiiotool --info "$1" | awk '{print $5}' | tr -d ,; }

# render CHAPTER NAME WIDTH HEIGHT OUTPUT: the renders.txt line NAME of CHAPTER, at WIDTH x HEIGHT
render() {
    options=$(awk -v name="$2" '$1 == name { $1 = ""; print; exit }' "chapters/$1/renders.txt")
    # shellcheck disable=SC2086  (options are words on purpose)
    "build/release/chapters/$1/ch$1" $options --width "$3" --height "$4" --out "$5" > /dev/null
}

remade=0
for dir in chapters/[0-9][0-9]_*/; do
    chapter=$(basename "$dir")
    [ -f "$dir/renders.txt" ] || continue
    for name in $(grep -v '^[[:space:]]*\(#\|$\)' "$dir/renders.txt" | awk '{print $1}'); do
        page_image="docs/images/$name"
        [ -f "$page_image" ] || continue
        echo "docs_images: $chapter -> $page_image"
        render "$chapter" "$name" "$(width_of "$page_image")" "$(height_of "$page_image")" "$page_image"
        remade=$((remade + 1))
    done
done

# side_by_side CHAPTER OUTPUT NAME... : CHAPTER's renders NAME..., each as high as OUTPUT, in a row
side_by_side() {
    chapter=$1
    output="docs/images/$2"; shift 2
    height=$(height_of "$output")
    inputs=""
    for name in "$@"; do
        render "$chapter" "$name" "$height" "$height" "$parts/$name"
        inputs="$inputs $parts/$name"
    done
    echo "docs_images: $chapter -> $output"
    # shellcheck disable=SC2086
    oiiotool $inputs --mosaic "$#x1" -o "$output"
    remade=$((remade + 1))
}
side_by_side 05_making_it_right 05_wood_grain.png 05_ct_jitter_off.png 05_ct_jitter_on.png
side_by_side 05_making_it_right 05_shading.png 05_ct_unshaded.png 05_ct_shade.png
side_by_side 05_making_it_right 05_preintegration.png 05_ct_shell_step0.25.png 05_ct_shell_step3.png 05_ct_shell_step3_pre.png
side_by_side 06_making_it_fast 06_mip_refine_peak.png 06_ct_mip_step1.5.png 06_ct_mip_step1.5_refined.png 06_ct_mip_converged.png
echo "docs_images: $remade pictures remade; changed (look at each before committing):"
git status --short docs/images
