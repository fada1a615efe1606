#!/usr/bin/env bash
# Installs a folder's npm packages exactly as its package-lock.json pins them (npm ci), once, and
# again only when the lock file changes.
#   tools/npm-ci.sh FOLDER
set -euo pipefail
dir=$1
stamp="$dir/node_modules/.phenorig-installed-lock"
if ! cmp -s "$dir/package-lock.json" "$stamp" 2> /dev/null; then
  echo "phenorig: npm ci in $dir" >&2
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$dir/package-lock.json" "$stamp"
fi
