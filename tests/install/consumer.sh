#!/usr/bin/env bash
# caligo as another project uses it: install the build into a scratch prefix, then build the
# consumer under examples/emulate-in-tests against it twice — through find_package(caligo) and
# through pkg-config — and run its test.
#   consumer.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -eu
build=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
example="$source/examples/emulate-in-tests"

echo "== find_package(caligo)"
cmake -S "$example" -B "$work/cmake" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/cmake" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/cmake/hybrid_display_test"

echo "== pkg-config caligo"
export PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
pkg-config --exists --print-errors caligo
# shellcheck disable=SC2046
c++ -O2 "$example/hybrid_display_test.cpp" $(pkg-config --cflags --libs caligo gtest_main) \
  -o "$work/pkg-config-test"
"$work/pkg-config-test"
echo "consumer: both builds passed"
