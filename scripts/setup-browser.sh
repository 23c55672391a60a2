#!/usr/bin/env bash
# Installs what the browser cross-check needs: Debian's Chromium, and three.js r92 plus
# playwright-core from tests/browser/package-lock.json. playwright-core never downloads a
# browser of its own; it drives /usr/bin/chromium. Also installs the DAP client the glint dap
# test drives it with (@vscode/debugadapter-testsupport) from tests/dap/package-lock.json.
# Usage: scripts/setup-browser.sh   (run as root on a fresh machine, or with chromium present)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

if ! dpkg-query -W -f='${Status}' chromium 2>/dev/null | grep -q "install ok installed"; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup-browser: chromium is missing (run as root, or install it)" >&2
    exit 2
  fi
  export DEBIAN_FRONTEND=noninteractive
  # A new machine's package lists may be absent or stale.
  apt-get update
  apt-get install -y --no-install-recommends chromium
fi

browser="$here/tests/browser"
stamp="$browser/node_modules/.glint-installed-lock.json"
# npm ci wipes node_modules and asks the registry, so skip it when the tree was installed from this lock file.
if ! cmp -s "$browser/package-lock.json" "$stamp" 2>/dev/null; then
  (cd "$browser" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
  cp "$browser/package-lock.json" "$stamp"
fi

dap="$here/tests/dap"
dap_stamp="$dap/node_modules/.glint-installed-lock.json"
if ! cmp -s "$dap/package-lock.json" "$dap_stamp" 2>/dev/null; then
  (cd "$dap" && npm ci --no-audit --no-fund)
  cp "$dap/package-lock.json" "$dap_stamp"
fi
