#!/usr/bin/env bash
# The package test: install osclab into a temporary prefix, build examples/cpp against it with a
# user's flags that Simbody's headers refuse (-DNDEBUG, -O3, C++20) after moving the prefix (the
# install is relocatable), run the example, and compare its gather file with the one the installed shell
# writes for the same motion: byte for byte.
#   bash tests/package/test_package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/osclab_package.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" ||
    { cat "$work/install.log" >&2; fail "cmake --install"; }
for f in include/osclab/osclab.h include/osclab/session/Session.h; do
    [ -f "$work/prefix/$f" ] || fail "$f not installed"
done
config=$(find "$work/prefix" -name osclabConfig.cmake)
[ -n "$config" ] || fail "osclabConfig.cmake not installed"
[ -f "$(dirname "$config")/osclabConfigVersion.cmake" ] || fail "no version file"
if grep -rl 'Simbody\.h\|SimTKcommon' "$work/prefix/include/osclab" > "$work/simbody.txt"; then
    fail "public headers include Simbody: $(cat "$work/simbody.txt")"
fi

for program in osclab study_lab4 study_integrators study_singularity study_redundancy \
    study_robustness study_force; do
    [ -x "$work/prefix/bin/$program" ] || fail "bin/$program not installed"
done
python_installed=0
if [ -f "$build/python/osclab/__init__.py" ]; then
    python_installed=1
    [ -f "$work/prefix/lib/python3/dist-packages/osclab/__init__.py" ] ||
        fail "the Python package is not installed under lib/python3/dist-packages"
fi

# Relocated: the package, its libraries and its data are found where the tree is now.
mv "$work/prefix" "$work/moved"
if [ "$python_installed" -eq 1 ]; then
    # The installed module, from the moved tree: its libraries and the kit PUMA found there.
    env -u OSCLAB_DATA PYTHONPATH="$work/moved/lib/python3/dist-packages" /usr/bin/python3 -c '
import os, sys, osclab
where = os.path.dirname(osclab.__file__)
assert where.startswith(sys.argv[1]), where
s = osclab.Session()
s.run(0.01)
print("package: the installed Python module runs from", where)
' "$work/moved" || fail "the installed Python module does not import and run from the moved tree"
    "$work/moved/bin/study_force" --help > /dev/null || fail "the installed study_force does not run"
fi
# The user's flags, which Simbody's own headers do not take.
cmake -S "$source/examples/cpp" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$work/moved" -DCMAKE_CXX_STANDARD=20 \
    -DCMAKE_CXX_FLAGS="-DNDEBUG -O3" > "$work/configure.log" 2>&1 ||
    { cat "$work/configure.log" >&2; fail "configuring the example with find_package(osclab)"; }
cmake --build "$work/example" > "$work/build.log" 2>&1 ||
    { cat "$work/build.log" >&2; fail "building the example"; }

mkdir -p "$work/api" "$work/shell"
(cd "$work/api" && env -u OSCLAB_DATA "$work/example/fr3_track" fr3_track.csv) > "$work/api.out" ||
    { cat "$work/api.out" >&2; fail "the example failed"; }
cat "$work/api.out"
data=$(sed -n 's/^data: //p' "$work/api.out")
case "$data" in
    "$work/moved/"*) ;;
    *) fail "the example found its data at '$data', not in the installed tree $work/moved" ;;
esac
osclab=$work/moved/bin/osclab
env -u OSCLAB_DATA "$osclab" run "$source/examples/cpp/fr3_track.osc" --out "$work/shell" \
    --model "$work/moved/share/osclab/models/fr3.urdf" > "$work/shell.out" 2>&1 ||
    { cat "$work/shell.out" >&2; fail "osclab run fr3_track.osc"; }
rows=$(($(wc -l < "$work/api/fr3_track.csv") - 1))
[ "$rows" -gt 600 ] || fail "the example's gather file has $rows rows"
cmp "$work/api/fr3_track.csv" "$work/shell/fr3_track.csv" ||
    fail "the API's gather file differs from the shell's"
echo "package: installed, example built with -DNDEBUG -O3 C++20, relocated; $rows rows, identical to the shell's"

# Khatib's quantities from a model file without a session (<osclab/model/OpSpaceData.h>, built
# with the user's flags): the same numbers as `osclab inspect --json` at the same state.
fr3_model=$work/moved/share/osclab/models/fr3.urdf
q="0.1 -0.5 0.3 -1.9 0.2 1.4 0.7"
dq="0.3 -0.2 0.1 0.4 -0.5 0.2 0.6"
"$work/example/quantities" "$fr3_model" $q --dq $dq > "$work/quantities.json" ||
    fail "the quantities example failed"
env -u OSCLAB_DATA "$osclab" inspect --model "$fr3_model" --q $q --dq $dq --json \
    > "$work/inspect.json" || fail "osclab inspect --json"
/usr/bin/python3 - "$work/quantities.json" "$work/inspect.json" <<'PY' || fail "the quantities differ from osclab inspect's"
import json, sys
import numpy as np
a, b = (json.load(open(f)) for f in sys.argv[1:])
worst = 0.0
for k in ["position", "J", "Jdot_qdot", "M", "b", "G", "Lambda", "mu", "p"]:
    x, y = np.array(a[k], dtype=float), np.array(b[k], dtype=float)
    assert x.shape == y.shape, (k, x.shape, y.shape)
    worst = max(worst, float(np.abs(x - y).max() / max(1.0, np.abs(y).max())))
assert worst < 1e-9, worst
print(f"package: quantities from the installed header equal osclab inspect's to {worst:.1e}")
PY

# A controller plugin of one's own against the installed package (examples/cpp/impedance), run by
# the installed osclab on the FR3, and rerun byte for byte when given the plugin again.
cmake -S "$source/examples/cpp/impedance" -B "$work/impedance" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$work/moved" -DCMAKE_CXX_STANDARD=20 \
    -DCMAKE_CXX_FLAGS="-DNDEBUG -O3" > "$work/impedance.log" 2>&1 ||
    { cat "$work/impedance.log" >&2; fail "configuring the impedance plugin"; }
cmake --build "$work/impedance" >> "$work/impedance.log" 2>&1 ||
    { cat "$work/impedance.log" >&2; fail "building the impedance plugin"; }
plugin=$work/impedance/libimpedance.so
mkdir -p "$work/plugin"
env -u OSCLAB_DATA "$osclab" run "$source/examples/cpp/impedance/impedance.osc" --out "$work/plugin" \
    --model "$work/moved/share/osclab/models/fr3.urdf" --controllers "$plugin" \
    > "$work/plugin.out" 2>&1 || { cat "$work/plugin.out" >&2; fail "osclab run --controllers"; }
grep -q '"kind": "plugin"' "$work/plugin/cimpedance.csv.json" || fail "the sidecar records no plugin"
env -u OSCLAB_DATA "$osclab" rerun "$work/plugin/cimpedance.csv.json" --out "$work/plugin/rerun" \
    --controllers "$plugin" > "$work/rerun.out" 2>&1 ||
    { cat "$work/rerun.out" >&2; fail "osclab rerun --controllers"; }
grep -q "byte-identical" "$work/rerun.out" || fail "the plugin's rerun is not byte-identical"
if env -u OSCLAB_DATA "$osclab" rerun "$work/plugin/cimpedance.csv.json" --out "$work/plugin/r2" \
    > "$work/refused.out" 2>&1; then
    fail "a rerun without the plugin ran"
fi
grep -q "pass it with --controllers" "$work/refused.out" || fail "the refusal does not say why"
echo "package: the impedance plugin built against the install, ran and reran byte for byte"
