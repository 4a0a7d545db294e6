#!/usr/bin/env bash
# nightly.sh: build washboard, make tonight's report, compare it with the accepted one.
#
#   cron:  30 2 * * * $HOME/washboard/scripts/nightly.sh
#   CI:    run it as a job step; keep $WORK/latest-compare/ as the job's artefact
#
# Exit status, the job's verdict:
#   0  tonight's report is the same as the accepted one (within compare's thresholds)
#   1  something changed: read $WORK/latest-compare/index.html
#   2  compare could not compare them (bad input): read its page, or its one error line
#   3  tonight's report was written, but runs or checks of its own failed (its one line on
#      stderr; summary.json lists them); it was compared all the same
#   4  the build, tonight's report or the script's own copying failed: nothing compared
#      (their own error line is printed)
#
# Environment:
#   SRC          a clone of the repository (default: the one this script is in)
#   WORK         reports, the accepted baseline, compare pages (default $HOME/washboard-nightly)
#   WASHBOARD    a washboard program to use instead of building SRC (for tests)
#   REPORT_ARGS  more arguments for `washboard report`, as shell words (default none)
#   PULL=0       do not `git pull` first
#
# To accept a report as the new baseline after reading its compare page:
#   WORK=... scripts/nightly.sh accept REPORT_DIR
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SRC=${SRC:-$here}
WORK=${WORK:-$HOME/washboard-nightly}
accepted=$WORK/accepted

# Replaces directory $2 by a copy of $1: the copy is made beside it first, so that a failure
# leaves the old one whole.
replace_with_copy() {
  rm -rf "$2.new" && cp -r "$1" "$2.new" && rm -rf "$2" && mv "$2.new" "$2"
}

if [[ ${1:-} == accept ]]; then
  [[ -f ${2:-}/summary.json ]] || { echo "nightly: usage: nightly.sh accept REPORT_DIR" >&2; exit 2; }
  replace_with_copy "$2" "$accepted" || exit 4
  echo "nightly: $2 accepted as the baseline"
  exit 0
fi

mkdir -p "$WORK/reports" || exit 4
tonight=$WORK/reports/$(date -u +%Y%m%dT%H%M%SZ)

program=${WASHBOARD:-}
if [[ -z $program ]]; then
  cd "$SRC" || exit 4
  if [[ ${PULL:-1} != 0 ]]; then git pull --ff-only || exit 4; fi
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DWASHBOARD_BENCH=OFF \
    >/dev/null || exit 4
  cmake --build build -j "$(nproc)" --target washboard || exit 4
  program=$SRC/build/washboard
fi

# The cache beside the reports is keyed by the program: tonight's numbers come from
# tonight's code. Older programs' entries are removed, least recently used first, once it
# holds 2 GB (--cache-limit-mb).
report_status=0
# shellcheck disable=SC2086  # REPORT_ARGS is shell words on purpose
eval "\"\$program\" report --quiet --out \"\$tonight\" ${REPORT_ARGS:-}" || report_status=$?
if [[ ! -f $tonight/summary.json ]]; then
  echo "nightly: tonight's report failed (status $report_status); nothing compared" >&2
  exit 4
fi

if [[ ! -d $accepted ]]; then
  replace_with_copy "$tonight" "$accepted" || exit 4
  echo "nightly: first run; $tonight accepted as the baseline"
  ((report_status == 0)) || exit 3
  exit 0
fi

status=0
"$program" compare "$accepted" "$tonight" --out "$tonight.compare" || status=$?
# The latest page is replaced only by a page: when compare wrote none (its one error line
# says why), the previous one stays.
if [[ -f $tonight.compare/index.html ]]; then
  replace_with_copy "$tonight.compare" "$WORK/latest-compare" || exit 4
  echo "nightly: verdict $status; page: $tonight.compare/index.html"
else
  echo "nightly: verdict $status; compare wrote no page (see its error above)"
fi
if ((status == 0 && report_status != 0)); then exit 3; fi
exit "$status"
