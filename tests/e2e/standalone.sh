#!/usr/bin/env bash
# The repository stands alone: a user clones it without the project's shared/ folder, so nothing
# in it may point there, and it names the paper, its license and how to cite it.
set -uo pipefail
root=$1
cd "$root" || exit 1
status=0
outside=$(git ls-files | grep -v '^tests/e2e/standalone.sh$' | xargs grep -lE 'MODEL\.md|\.\./shared|/work/' 2> /dev/null)
[ -z "$outside" ] || { echo "FAIL: files point outside the repository: $outside"; status=1; }
for f in LICENSE CITATION.cff docs/model.md docs/outputs.md; do
  [ -s "$f" ] || { echo "FAIL: no $f"; status=1; }
done
grep -q "compaction band formation in porous sedimentary rock" README.md ||
  { echo "FAIL: the README does not name the paper"; status=1; }
grep -q "^cff-version: 1.2.0" CITATION.cff || { echo "FAIL: CITATION.cff is not CFF 1.2.0"; status=1; }
[ "$status" -eq 0 ] && echo "ok: the repository stands alone"
exit "$status"
