#!/usr/bin/env bash
# Hand-eye calibration from the command line: unveil-make-handeye-views
# renders a chessboard on the table of data/scenes/vine.yaml from 15 flange
# poses, unveil-handeye solves the mount and checks it against the scene
# file's: it agrees (exit 0) when the camera sits where the file says, and
# differs (exit 1, the distance named) when it sits 4.5 mm and 0.8° off,
# the mount found being the true one. A missing image and a bad field get
# one line naming the file.
# Usage: handeye_cli_test.sh BIN_DIR SCENE WORK_DIR
set -euo pipefail
bin=$1 scene=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$bin/unveil-make-handeye-views" --scene "$scene" --out "$work/ok" > "$work/ok.out"
"$bin/unveil-handeye" --pairs "$work/ok/pairs.yaml" --check "$scene" > "$work/ok.check" ||
  { cat "$work/ok.check"; fail "the scene's own mount did not pass its check"; }
grep -q "agrees with the calibrated one" "$work/ok.check" || fail "no agreement line"
[ "$(grep -c 'reprojected' "$work/ok.check")" -eq 15 ] || fail "not every board found"
mount_is() {  # FILE x y z roll pitch yaw: the mount file's within 0.1 mm and 0.02°
  python3 - "$@" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"mount: \{position: \[([^\]]*)\], rpy: \[([^\]]*)\]", text)
got = [float(x) for x in (m.group(1) + "," + m.group(2)).split(",")]
want = [float(x) for x in sys.argv[2:]]
bad = [(g, w) for k, (g, w) in enumerate(zip(got, want)) if abs(g - w) > (1e-4 if k < 3 else 0.02)]
sys.exit("mount %s, expected %s" % (got, want) if bad else 0)
PY
}
mount_is "$work/ok/mount.yaml" 0 0.05 0.02 0 0 0 || fail "the mount file does not hold the scene's mount"

# The camera really 4 mm, -2 mm off and turned by (0.5, -0.6, 0.3)°.
"$bin/unveil-make-handeye-views" --scene "$scene" --out "$work/off" --true-mount 0.004 0.05 0.018 0.5 -0.6 0.3 \
  > "$work/off.out"
status=0
"$bin/unveil-handeye" --pairs "$work/off/pairs.yaml" --check "$scene" > "$work/off.check" || status=$?
[ "$status" -eq 1 ] || { cat "$work/off.check"; fail "a perturbed mount passed the check (exit $status)"; }
grep -q "DIFFERS from the calibrated one: 4\.[0-9]* mm and 0\.8[0-9]* deg apart" "$work/off.check" ||
  { cat "$work/off.check"; fail "the difference is not 4.5 mm and 0.84 deg"; }
# The mount found is the true one.
mount_is "$work/off/mount.yaml" 0.004 0.05 0.018 0.5 -0.6 0.3 || fail "the mount found is not the true one"

# Bad input: one line naming the file.
mv "$work/ok/view_03.png" "$work/ok/moved.png"
status=0
"$bin/unveil-handeye" --pairs "$work/ok/pairs.yaml" > /dev/null 2> "$work/missing.err" || status=$?
[ "$status" -eq 2 ] || fail "a missing image gave exit $status"
grep -q "view_03.png: cannot read the image: no such file (poses\[2\] of .*pairs.yaml)" "$work/missing.err" ||
  { cat "$work/missing.err"; fail "the missing image is not named"; }
[ "$(wc -l < "$work/missing.err")" -eq 1 ] || { cat "$work/missing.err"; fail "the error is not one line"; }
sed 's/square: 0.02/square: -1/' "$work/off/pairs.yaml" > "$work/bad.yaml"
status=0
"$bin/unveil-handeye" --pairs "$work/bad.yaml" > /dev/null 2> "$work/bad.err" || status=$?
[ "$status" -eq 2 ] || fail "a bad square gave exit $status"
grep -q "bad.yaml:[0-9]*: chessboard: square must be in (0, 1\] m, got -1" "$work/bad.err" ||
  { cat "$work/bad.err"; fail "the bad square is not named"; }
echo "PASS"
