#!/bin/sh
# Writes granular.pc (shared library) and granular-static.pc (static library) for
# pkg-config from the templates beside this script.
#
#   sh bindings/pkgconfig/generate.sh [--prefix DIR] [--libdir DIR] [--includedir DIR]
#                                     [--out DIR] [--no-rpath]
#
# Defaults suit a build tree: libdir = <repo>/target/release (where
# `cargo build --release` puts libgranular.a and libgranular.so), includedir =
# <repo>/include, out = libdir, and an rpath to libdir so that programs linked
# against the shared library run without LD_LIBRARY_PATH. For an installation, e.g.:
#   sh bindings/pkgconfig/generate.sh --prefix /usr/local --no-rpath \
#       --out /usr/local/lib/pkgconfig
# (libdir and includedir then default to PREFIX/lib and PREFIX/include.)
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
prefix=""
libdir=""
includedir=""
out=""
rpath=1

while [ $# -gt 0 ]; do
    case "$1" in
        --prefix) prefix=$2; shift 2 ;;
        --libdir) libdir=$2; shift 2 ;;
        --includedir) includedir=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --no-rpath) rpath=0; shift ;;
        -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
        *) echo "generate.sh: unknown option $1" >&2; exit 2 ;;
    esac
done

if [ -n "$prefix" ]; then
    : "${libdir:=$prefix/lib}"
    : "${includedir:=$prefix/include}"
else
    prefix=$root
    : "${libdir:=$root/target/release}"
    : "${includedir:=$root/include}"
fi
: "${out:=$libdir}"

version=$(sed -n 's/^version *= *"\([^"]*\)".*/\1/p' "$root/Cargo.toml" | head -n 1)
# Native libraries of the static library on Linux (glibc); see the templates.
native_libs="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"
if [ "$rpath" = 1 ]; then
    rpath_flag=" -Wl,-rpath,\${libdir}"
else
    rpath_flag=""
fi

mkdir -p "$out"
for name in granular granular-static; do
    sed -e "s|@PREFIX@|$prefix|g" \
        -e "s|@LIBDIR@|$libdir|g" \
        -e "s|@INCLUDEDIR@|$includedir|g" \
        -e "s|@VERSION@|$version|g" \
        -e "s|@RPATH@|$rpath_flag|g" \
        -e "s|@NATIVE_LIBS@|$native_libs|g" \
        "$here/$name.pc.in" > "$out/$name.pc"
done
echo "wrote $out/granular.pc and $out/granular-static.pc"
