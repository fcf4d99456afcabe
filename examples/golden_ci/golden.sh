#!/bin/sh
# Golden trajectories in your own CI, with the granular command (docs/golden-ci.md).
#
#   ./golden.sh record          record a golden for every scene in scenes/ (once; commit goldens/)
#   ./golden.sh verify          replay every golden with this build: exit 0 if all agree,
#                               1 if one diverges (its report on stdout), 2 on bad input
#   ./golden.sh bless [NAME]    after an intended change: record again, show the diff
#                               against the committed golden, then replace it
#
# Settings (environment): GRANULAR (the program, default `granular`), SCENES (default
# scenes), GOLDENS (default goldens), RECORD_OPTS (what a golden keeps: the trace hash
# every K events and a checkpoint every M; see docs/golden-ci.md for the bytes).
set -eu

GRANULAR=${GRANULAR:-granular}
SCENES=${SCENES:-scenes}
GOLDENS=${GOLDENS:-goldens}
RECORD_OPTS=${RECORD_OPTS:---hash-every 1000 --checkpoint-every 100000}

usage() {
    sed -n '4,9p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}

# record SCENE OUT: one golden, written whole or not at all.
record() {
    # shellcheck disable=SC2086 # RECORD_OPTS is a list of options
    "$GRANULAR" trace record "$1" -o "$2" $RECORD_OPTS
}

scenes() {
    found=0
    for s in "$SCENES"/*.toml; do
        [ -f "$s" ] || continue
        found=1
        echo "$s"
    done
    if [ "$found" = 0 ]; then
        echo "golden.sh: no scene files (*.toml) in $SCENES/" >&2
        exit 2
    fi
}

case ${1:-} in
record)
    mkdir -p "$GOLDENS"
    for s in $(scenes); do
        record "$s" "$GOLDENS/$(basename "$s" .toml).trace"
    done
    ;;
verify)
    worst=0
    count=0
    for g in "$GOLDENS"/*.trace; do
        if [ ! -f "$g" ]; then
            echo "golden.sh: no goldens (*.trace) in $GOLDENS/: run ./golden.sh record and commit them" >&2
            exit 2
        fi
        count=$((count + 1))
        rc=0
        "$GRANULAR" trace verify "$g" || rc=$?
        if [ "$rc" -gt "$worst" ]; then worst=$rc; fi
    done
    case $worst in
    0) echo "golden.sh: all $count goldens agree with this build" ;;
    1) echo "golden.sh: GOLDEN TRAJECTORY MISMATCH (see the report above; after an intended change: ./golden.sh bless)" >&2 ;;
    *) echo "golden.sh: a golden could not be checked (see the message above)" >&2 ;;
    esac
    exit "$worst"
    ;;
bless)
    mkdir -p "$GOLDENS"
    for s in $(scenes); do
        name=$(basename "$s" .toml)
        if [ -n "${2:-}" ] && [ "$2" != "$name" ]; then continue; fi
        old="$GOLDENS/$name.trace"
        new="$GOLDENS/.$name.new.trace"
        record "$s" "$new"
        if [ -f "$old" ]; then
            echo "--- the committed golden against the new run ($old):"
            rc=0
            "$GRANULAR" trace diff "$old" "$new" || rc=$?
            if [ "$rc" -ge 2 ]; then
                rm -f "$new"
                exit "$rc"
            fi
            if [ "$rc" = 0 ]; then echo "(no change: the golden stays as it is)"; fi
        fi
        mv "$new" "$old"
        echo "blessed $old"
    done
    ;;
*)
    usage
    ;;
esac
