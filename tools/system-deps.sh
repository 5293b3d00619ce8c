#!/usr/bin/env bash
# The Debian packages the kit needs beside its Python lock, listed once for `make demo`, `make test` and CI.
#
#   tools/system-deps.sh demo|test            install what that command needs and is missing (apt-get, as root)
#   tools/system-deps.sh demo|test --check    only print what is missing; exit 1 if anything is
#
# Where installing is impossible (not root, no apt-get) it names the packages and the command, and exits 1:
# a sandbox test that silently skips proves nothing.
set -euo pipefail

usage() { echo "usage: $0 demo|test [--check]" >&2; exit 2; }
[ $# -ge 1 ] || usage

# package -> the program it provides (how we tell it is installed)
declare -A provides=([bubblewrap]=bwrap [chromium]=chromium [chromium-driver]=chromedriver)
case "$1" in
    demo) packages=(bubblewrap) ;;                          # the sandbox of `course grade`
    test) packages=(bubblewrap chromium chromium-driver) ;; # the sandbox, and the browser tests
    *) usage ;;
esac

missing=()
for p in "${packages[@]}"; do
    command -v "${provides[$p]}" >/dev/null 2>&1 || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "${2:-}" = "--check" ]; then
    echo "${missing[*]}"
    exit 1
fi

command="apt-get update && apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null 2>&1; then
    echo "error: 'make $1' needs these Debian packages, which are not installed: ${missing[*]}" >&2
    echo "       install them as root, then run 'make $1' again:" >&2
    echo "           sudo sh -c '$command'" >&2
    exit 1
fi

echo "installing system packages for 'make $1': ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
for p in "${missing[@]}"; do
    command -v "${provides[$p]}" >/dev/null 2>&1 || { echo "error: $p installed but ${provides[$p]} not found" >&2; exit 1; }
done
