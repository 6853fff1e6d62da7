#!/usr/bin/env bash
# The installed package, as a user of it sees it: `cmake --install` into a fresh prefix, then from that
# prefix alone the certnav binary (with its bundled scenes), the example consumer configured with
# find_package(certnav) and built, the Python module imported and its pytest suite, and the Python
# example. Registered in ctest by tests/CMakeLists.txt:  install_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
python=${3:-/usr/bin/python3}
work="$build/package-test"
prefix="$work/prefix"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"

fail() { echo "install_test: $*" >&2; exit 1; }
for f in bin/certnav include/certnav/lib/disc_cover.hpp include/certnav/version.hpp lib/cmake/certnav/certnavConfig.cmake \
         lib/cmake/certnav/certnavConfigVersion.cmake lib/cmake/certnav/certnavTargets.cmake lib/libcertnav_lib.so \
         share/certnav/scenes/scene1.json share/doc/certnav/LICENSE; do
  [ -e "$prefix/$f" ] || fail "$f was not installed"
done
# No private header and no CGAL/OMPL/SUNDIALS header leaks into the installed tree.
if grep -rlE '#include <(CGAL|ompl|cvodes|sundials|ceres)/' "$prefix/include"; then fail "a public header includes a private dependency"; fi

# The installed binary runs from anywhere and finds the installed scenes (the source tree's are not used).
version=$("$prefix/bin/certnav" --version)
[ -n "$version" ] || fail "certnav --version printed nothing"
(cd "$work" && "$prefix/bin/certnav" -q simulate "$prefix/share/certnav/scenes/scene1.json" --robots 1 --timeout 2 --out "$work/run" > /dev/null) \
  || [ $? -eq 1 ] || fail "the installed certnav could not simulate"
[ -f "$work/run/manifest.json" ] || fail "the installed certnav wrote no run"

# The example consumer, against the installed tree only.
cmake -S "$source/examples/consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/consumer.log"
cmake --build "$work/consumer" >> "$work/consumer.log"
consumer="$work/consumer/certify_map_corridor"
map="$prefix/share/certnav/scenes/maps/willow-garage/willow-full.yaml"
"$consumer" "$map" 45 10 48 10 || fail "a clear corridor was not certified"
if "$consumer" "$map" 10 10.5 13 10.5; then fail "a tube through walls was certified"; fi
set +e; "$consumer" "$work/nowhere.yaml" 0 0 1 1 2> "$work/bad.err"; code=$?; set -e
[ $code -eq 2 ] && grep -q nowhere.yaml "$work/bad.err" || fail "a missing map did not give exit code 2 naming it"

# The installed Python module and its suite.
site=$(find "$prefix" -name __init__.py -path '*certnav/__init__.py' -printf '%h\n' | head -1)
[ -n "$site" ] || fail "the Python package was not installed"
export PYTHONPATH="$(dirname "$site")" PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg
"$python" -c "import certnav, sys; assert certnav.__file__.startswith('$prefix'), certnav.__file__; assert certnav.__version__ == '$version'"
CERTNAV_BINARY="$prefix/bin/certnav" "$python" -m pytest -q -p no:cacheprovider "$source/python/tests"
"$python" "$source/examples/python/plot_run.py" "$work/example"
[ -s "$work/example/run.png" ] || fail "the Python example drew nothing"
echo "install_test: the installed package works ($prefix)"
