#!/usr/bin/env bash
# Builds the dashboard (host/app/web: TypeScript, Preact, uPlot, three.js) into build/web, which
# phenorigd serves at / (restart phenorigd to pick up a new build). Type-checks first. Every
# module is bundled: the dashboard fetches nothing from the internet at run time.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/npm-ci.sh host/app/web
echo "== dashboard: type check and build into build/web"
(cd host/app/web && npx tsc --noEmit && PHENORIG_WEB_OUT="$PWD/../../../build/web" npx vite build --logLevel warn)
test -f build/web/index.html || { echo "the dashboard build wrote no build/web/index.html"; exit 1; }
