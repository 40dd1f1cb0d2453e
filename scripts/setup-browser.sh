#!/usr/bin/env bash
# Installs headless Chromium and its WebDriver for the report's browser
# tests (Debian packages; idempotent). Without them those tests skip with a
# message, so a machine without apt still runs every other test.
set -euo pipefail
cd "$(dirname "$0")"
bash apt-packages.sh setup-browser chromium chromium-driver ||
  echo "setup-browser: the browser tests will skip" >&2
