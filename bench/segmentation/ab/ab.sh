#!/usr/bin/env bash
# A/B timing of two revisions of the Felzenszwalb segmenter in one process (see ab_main.cpp).
#   bench/segmentation/ab/ab.sh OLD_REV NEW_REV IMAGE.ppm [ROUNDS] [SIGMA]
# NEW_REV may be "worktree" (the checkout as it is). Builds with the project's flags for
# the hot files (-O3 -fno-math-errno) into a temporary directory; needs g++ and CLI11.
# The program's own options (IMAGE.ppm [ROUNDS] [SIGMA]): ab.sh OLD NEW --help.
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
if [[ $# -lt 3 ]]; then
  echo "ab.sh: needs OLD_REV NEW_REV IMAGE.ppm (run with --help for usage)" >&2
  exit 2
fi
old=$1 new=$2; shift 2
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
objs=()
for v in old new; do
  rev=${!v}
  src=$tmp/src_$v
  mkdir -p "$src"
  if [[ $rev == worktree ]]; then
    cp -r "$repo/perception" "$src/"
  else
    git -C "$repo" archive "$rev" perception/segmentation perception/core | tar -x -C "$src"
  fi
  for f in "$src"/perception/segmentation/src/felzenszwalb.cpp "$src"/perception/segmentation/src/gaussian_smoothing.cpp \
           "$repo"/bench/segmentation/ab/variant.cpp; do
    o=$tmp/$v.$(basename "$f" .cpp).o
    g++ -std=c++23 -O3 -fno-math-errno -DNDEBUG -Dfooting=footing_$v -DVARIANT=$v \
      -I"$src"/perception/segmentation/include -I"$src"/perception/core/include -c "$f" -o "$o"
    objs+=("$o")
  done
done
# The command line is footing::tool's (header-only, over Debian's CLI11 in /usr/include).
g++ -std=c++23 -O2 -I"$repo"/platform/tool/include "$repo"/bench/segmentation/ab/ab_main.cpp "${objs[@]}" -o "$tmp/ab"
"$tmp/ab" "$@"
