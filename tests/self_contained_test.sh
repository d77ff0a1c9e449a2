#!/usr/bin/env bash
# The repository stands on its own: no file may point at the design notes or the paper the
# project was started from, which live outside it and are not shipped. What the code relies on
# is written into docs/ (scenarios.md, cli.md, model.md, platform.md) and pointed at there.
# Checks every tracked file (git grep) or, without git, every file under the source tree.
# CTest `self_contained`.
#   tests/self_contained_test.sh [SOURCE_DIR]
set -euo pipefail

root=$(cd "${1:-$(dirname "$0")/..}" && pwd -P)
cd "$root"

# Written with bracket classes so that this file does not match itself.
pattern='[.][.]/shared|shared/(design|paper)|scenario[-]format|platform[-]facts'

# The pattern must catch what it is for, or the test would pass on anything (the samples are
# assembled from pieces, again so that this file does not match itself).
sh=shared sf=scenario pf=platform
for bad in "../$sh/x" "see $sh/design/model.md" "$sh/paper/p.md" "$sf-format.md" "$pf-facts"; do
  if ! printf '%s\n' "$bad" | grep -qE "$pattern"; then
    echo "self_contained: the pattern misses '$bad'" >&2
    exit 1
  fi
done

if command -v git >/dev/null && top=$(git rev-parse --show-toplevel 2>/dev/null) &&
   [ "$(cd "$top" && pwd -P)" = "$root" ]; then
  how="tracked files (git grep)"
  hits=$(git grep -nIE "$pattern" -- . || true)
else
  how="files under $root (no git checkout)"
  hits=$(grep -rnIE --exclude-dir=.git --exclude-dir=build --exclude-dir=out "$pattern" . || true)
fi

if [ -n "$hits" ]; then
  echo "$hits" >&2
  echo "self_contained: $(printf '%s\n' "$hits" | wc -l) reference(s) to files outside the repository in $how;" \
       "write what is needed into docs/ in our own words and point there" >&2
  exit 1
fi
echo "self_contained: no reference outside the repository in $how"
