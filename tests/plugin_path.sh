#!/usr/bin/env bash
# plugin_path.sh GAINTUNE DE_PLUGIN OTHER_PLUGIN WORKDIR: --plugin loads the file it names.
# A bare "de.so" must load ./de.so even when LD_LIBRARY_PATH holds another de.so (dlopen of a
# bare name searches the library path); the same file loaded twice (environment + flag) is fine.
set -u
g=$1 de=$2 other=$3 work=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work/cwd" "$work/libpath" || exit 1
cp "$de" "$work/cwd/de.so"
cp "$other" "$work/libpath/de.so"  # a different library under the same name
cd "$work/cwd" || exit 1
out=$("$g" --plugin de.so optimizers 2>&1) || fail "relative --plugin de.so: $out"
echo "$out" | grep -q '^de — ' || fail "de not listed: $out"
out=$(LD_LIBRARY_PATH="$work/libpath" "$g" --plugin de.so optimizers 2>&1) || fail "with LD_LIBRARY_PATH: $out"
echo "$out" | grep -q '^de — ' || fail "with LD_LIBRARY_PATH, de not listed: $out"
echo "ok: --plugin de.so loads ./de.so, also with LD_LIBRARY_PATH holding another de.so"
out=$(GAINTUNE_PLUGIN_PATH="$work/cwd" "$g" --plugin de.so --plugin ./de.so optimizers 2>&1) || fail "loaded twice: $out"
[ "$(echo "$out" | grep -c '^de — ')" = 1 ] || fail "de listed other than once: $out"
echo "ok: the same plugin through GAINTUNE_PLUGIN_PATH and twice through --plugin loads once"
