#!/usr/bin/env bash
# Every document a tracked file cites (README.md, docs/TRACKING.md, CONFIG.md, ...) must be in the
# repository: a citation is resolved against the repository root, the citing file's folder and
# docs/. Prints each citation that resolves nowhere and exits 1 if there is any.
#   scripts/check-doc-references.sh [REPO_ROOT]
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"
status=0
while IFS= read -r file; do
  dir=$(dirname "$file")
  while IFS= read -r ref; do
    [[ -z $ref ]] && continue
    ref=${ref#./}
    ref=${ref#/}
    if [[ -f $ref || -f $dir/$ref || -f docs/$ref || -f docs/$(basename "$ref") && $ref != */* ]]; then
      continue
    fi
    echo "$file: cites $ref, which is not in the repository"
    status=1
  done < <(grep -ohE '[A-Za-z0-9_./-]*[A-Z][A-Za-z_]*\.md' "$file" | sort -u)
done < <(git ls-files '*.h' '*.cc' '*.txt' '*.cmake' '*.in' '*.sh' '*.md' 'Makefile' '.ci/*')
exit $status
