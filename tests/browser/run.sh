#!/usr/bin/env bash
# Runs the dashboard's browser tests (ctest's browser.dashboard): Playwright's locked version,
# Debian's Chromium, the built dashboard. Screenshots land in $PHENORIG_BROWSER_OUT/pages/.
set -euo pipefail
cd "$(dirname "$0")"
: "${PHENORIG_WEB_DIR:?}" "${PHENORIG_BIN_DIR:?}"
test -f "$PHENORIG_WEB_DIR/index.html" || { echo "no dashboard in $PHENORIG_WEB_DIR: run tools/web.sh first"; exit 1; }
test -x /usr/bin/chromium || { echo "no /usr/bin/chromium: run tools/install-deps.sh"; exit 1; }
../../tools/npm-ci.sh .
mkdir -p "${PHENORIG_BROWSER_OUT:-test-results}/pages"
exec npx playwright test
