#!/usr/bin/env bash
# Installs the Debian/Ubuntu packages among PACKAGE... that are missing
# (idempotent: does nothing when all are installed; sudo when not root).
#   usage: apt-packages.sh WHO PACKAGE...   (WHO prefixes the messages)
# Exits 1 without apt-get, naming what to install by hand.
set -euo pipefail
who=$1
shift
missing=()
for package in "$@"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
command -v apt-get >/dev/null || {
  echo "$who: no apt-get; install by hand: ${missing[*]}" >&2
  exit 1
}
sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
echo "$who: installing ${missing[*]}" >&2
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
