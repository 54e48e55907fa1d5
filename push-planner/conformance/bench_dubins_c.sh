#!/usr/bin/env bash
# Builds Walker's dubins C library (PyPI sdist 1.0.1) with bench_dubins_c.c and runs it.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -m pip download --quiet --no-deps --no-binary :all: dubins==1.0.1 -d "$tmp"
tar xzf "$tmp"/dubins-1.0.1.tar.gz -C "$tmp"
src="$tmp/dubins-1.0.1/dubins"
cc -O2 -I "$src/include" "$src/src/dubins.c" "$here/bench_dubins_c.c" -lm -o "$tmp/bench"
"$tmp/bench"
